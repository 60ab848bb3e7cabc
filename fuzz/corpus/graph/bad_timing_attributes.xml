<graph>
  <thread name="busy" priority="10" spin_us="50"/>  <!-- expect: thread 'busy': spin_us needs normal scheduling -->
  <stage name="none" type="testkit.counter"/>  <!-- expect: stage 'none': give rate_hz (run periodically) or trigger="<input>" -->
  <stage name="both" type="testkit.sink" rate_hz="10" trigger="in"/>  <!-- expect: stage 'both': give rate_hz or trigger, not both -->
  <stage name="wrong" type="testkit.sink" trigger="input"/>  <!-- expect: stage 'wrong': trigger 'input' is not an input of type 'testkit.sink' (did you mean 'in'?) -->
  <stage name="threaded" type="testkit.counter" rate_hz="10" thread="vision"/>  <!-- expect: stage 'threaded': thread 'vision' is not declared -->
  <stage name="policy" type="testkit.counter" rate_hz="10" deadline_ms="5" on_miss="panic"/>  <!-- expect: stage 'policy': attribute on_miss: 'panic' is not one of log|disable|stop -->
  <connect from="none.out" to="both.in"/>
  <connect from="threaded.out" to="wrong.in"/>
</graph>
