<graph speed="3">  <!-- expect: <graph>: unknown attribute 'speed' -->
  <stage name="a" type="testkit.counter" rate="10"/>  <!-- expect: <stage>: unknown attribute 'rate' --> <!-- expect: stage 'a': give rate_hz -->
  <connect from="a.out" to="b.in" policy="fifo"/>  <!-- expect: <connect>: unknown attribute 'policy' -->
  <stage name="b" type="testkit.sink" trigger="in"/>
</graph>
