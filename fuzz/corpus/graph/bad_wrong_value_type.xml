<graph>
  <stage name="p" type="testkit.params" rate_hz="10">
    <param name="count" value="three"/>  <!-- expect: stage 'p': parameter 'count' (int): 'three' is not an integer -->
    <param name="flag" value="maybe"/>  <!-- expect: stage 'p': parameter 'flag' (bool): 'maybe' is not a bool -->
    <param name="offset_m" value="1,2"/>  <!-- expect: stage 'p': parameter 'offset_m' (double[], m): needs 3 values, got 2 -->
  </stage>
  <stage name="q" type="testkit.counter" rate_hz="ten"/>  <!-- expect: stage 'q': attribute rate_hz: 'ten' is not a number -->
</graph>
