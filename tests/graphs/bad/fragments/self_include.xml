<graph>
  <include file="self_include.xml"/>  <!-- expect(include_with_problems.xml): include 'self_include.xml' includes itself -->
</graph>
