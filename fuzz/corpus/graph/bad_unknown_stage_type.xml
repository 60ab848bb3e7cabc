<graph>
  <stage name="a" type="testkit.countr" rate_hz="10"/>  <!-- expect: stage 'a': unknown stage type 'testkit.countr' (did you mean 'testkit.counter'?) -->
  <stage name="b" type="nosuch.thing" rate_hz="10"/>  <!-- expect: stage 'b': unknown stage type 'nosuch.thing' (known types: -->
  <connect from="a.out" to="b.in"/>
</graph>
