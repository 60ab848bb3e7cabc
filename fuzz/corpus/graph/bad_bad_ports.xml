<graph>
  <stage name="a" type="testkit.counter" rate_hz="10"/>
  <stage name="sink" type="testkit.sink" trigger="in"/>
  <connect from="a.output" to="sink.in"/>  <!-- expect: connect a.output -> sink.in: stage 'a' (type testkit.counter) has no output 'output' (did you mean 'out'?) -->
  <connect from="sink.in" to="a.out"/>  <!-- expect: connect sink.in -> a.out: 'sink.in' is an input; this end must name an output --> <!-- expect: 'a.out' is an output; 'to' must name an input -->
  <connect from="a.out" to="nobody.in"/>  <!-- expect: connect a.out -> nobody.in: no stage 'nobody' -->
  <connect from="a" to="sink.in"/>  <!-- expect: connect a -> sink.in: 'a' is not stage.port -->
  <tap port="sink.in" topic="rt/x"/>  <!-- expect: tap sink.in: 'sink.in' is an input; this end must name an output -->
  <tap port="a.out" topic="/bad topic"/>  <!-- expect: tap a.out: topic '/bad topic' must be [A-Za-z0-9_/]+ -->
  <path name="p" from="sink" to="a"/>  <!-- expect: path 'p': no connections lead from 'sink' to 'a' -->
</graph>
