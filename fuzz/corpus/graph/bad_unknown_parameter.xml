<graph>
  <stage name="a" type="testkit.counter" rate_hz="10">
    <param name="stop_aftr" value="3"/>  <!-- expect: stage 'a': unknown parameter 'stop_aftr' for type 'testkit.counter' (did you mean 'stop_after'?) -->
  </stage>
  <stage name="b" type="testkit.sink" trigger="in"/>
  <connect from="a.out" to="b.in"/>
</graph>
