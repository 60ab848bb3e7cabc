<graph>
  <stage name="counts" type="testkit.counter" rate_hz="10"/>
  <stage name="sink" type="testkit.sink" rate_hz="10"/>  <!-- expect: stage 'sink': required input 'in' (testkit.Count) is not connected -->
  <stage name="relay" type="testkit.relay" trigger="in"/>  <!-- expect: stage 'relay': trigger input 'in' is not connected -->
  <stage name="optional" type="testkit.workload" rate_hz="10"/>
</graph>
