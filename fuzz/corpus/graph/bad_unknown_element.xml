<graph>
  <stage name="a" type="testkit.counter" rate_hz="10"/>
  <stagee name="b" type="testkit.counter" rate_hz="10"/>  <!-- expect: unknown element <stagee> -->
  <stage name="c" type="testkit.counter" rate_hz="10">
    <parameter name="stop_after" value="1"/>  <!-- expect: stage 'c': unknown element <parameter> -->
  </stage>
</graph>
