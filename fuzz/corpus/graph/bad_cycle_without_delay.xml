<graph>
  <stage name="w1" type="testkit.workload" rate_hz="10"/>
  <stage name="w2" type="testkit.workload" rate_hz="10"/>
  <connect from="w1.out" to="w2.in"/>  <!-- expect: cycle without a delay (mark one of its connections delay="true"): w1 -> w2 -> w1 -->
  <connect from="w2.out" to="w1.in"/>
  <stage name="w3" type="testkit.workload" rate_hz="10"/>
  <stage name="w4" type="testkit.workload" rate_hz="10"/>
  <connect from="w3.out" to="w4.in"/>
  <connect from="w4.out" to="w3.in" delay="true"/>
</graph>
