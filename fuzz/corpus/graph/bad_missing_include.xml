<graph>
  <include file="fragments/does_not_exist.xml"/>  <!-- expect: include 'fragments/does_not_exist.xml': file not found -->
  <stage name="a" type="testkit.counter" rate_hz="10"/>
</graph>
