<graph name="two stages">
  <stage name="a" type="testkit.counter" rate_hz="10"/>
  <stage name="b" type="testkit.sink" trigger="in" deadline_ms="0"/>  <!-- expect(include_with_problems.xml): stage 'b': attribute deadline_ms: 0 is out of range (0, 1e+12] -->
</graph>
