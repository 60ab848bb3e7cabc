<graph>
  <stage name="v" type="testkit.value_source" rate_hz="10"/>
  <stage name="s" type="testkit.value_sink" trigger="in"/>
  <connect from="v.out" to="s.in"/>
  <tap port="v.out" topic="rt/value"/>  <!-- expect: tap v.out: no tap codec for message type 'testkit.Value' (the type of 'v.out') -->
  <tap port="v.out" topic="rt/alight/timing"/>  <!-- expect: tap v.out: topic 'rt/alight/timing' is the timing monitor's own --> <!-- expect: no tap codec for message type 'testkit.Value' -->
</graph>
