<graph>
  <stage name="a" type="testkit.counter" rate_hz="100" deadline_ms="20"/>  <!-- expect: stage 'a': deadline 20 ms is longer than the period 10 ms (rate_hz 100) -->
  <stage name="b" type="testkit.counter" rate_hz="100" deadline_ms="10"/>
</graph>
