<graph>
  <include file="fragments/two_stages.xml"/>
  <include file="fragments/self_include.xml"/>
  <connect from="a.out" to="b.in"/>
</graph>
