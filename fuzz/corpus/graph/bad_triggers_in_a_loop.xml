<graph>
  <stage name="r1" type="testkit.relay" trigger="in"/>
  <stage name="r2" type="testkit.relay" trigger="in"/>
  <connect from="r1.out" to="r2.in"/>  <!-- expect: stages trigger each other in a loop with no periodic stage, it would never rest: r1 -> r2 -> r1 -->
  <connect from="r2.out" to="r1.in" delay="true"/>
</graph>
