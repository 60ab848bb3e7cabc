<graph>
  <stage name="counts" type="testkit.counter" rate_hz="10"/>
  <stage name="values" type="testkit.value_sink" trigger="in"/>
  <connect from="counts.out" to="values.in"/>  <!-- expect: connect counts.out -> values.in: type mismatch: 'counts.out' sends testkit.Count, 'values.in' takes testkit.Value -->
</graph>
