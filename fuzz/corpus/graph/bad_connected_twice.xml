<graph>
  <stage name="a" type="testkit.counter" rate_hz="10"/>
  <stage name="b" type="testkit.counter" rate_hz="10"/>
  <stage name="sink" type="testkit.sink" trigger="in"/>
  <connect from="a.out" to="sink.in"/>
  <connect from="a.out" to="sink.in"/>  <!-- expect: connect a.out -> sink.in: connected twice (first at line 5) -->
  <connect from="b.out" to="sink.in"/>  <!-- expect: connect b.out -> sink.in: input 'sink.in' is already connected to 'a.out' (line 5); an input takes one connection -->
</graph>
