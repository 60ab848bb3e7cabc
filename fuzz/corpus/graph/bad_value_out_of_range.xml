<graph>
  <stage name="p" type="testkit.params" rate_hz="10">
    <param name="count" value="11"/>  <!-- expect: stage 'p': parameter 'count' (int): 11 is out of range [1, 10] -->
    <param name="gain" value="-0.5"/>  <!-- expect: stage 'p': parameter 'gain' (double, 1): -0.5 is out of range [0, 1] -->
    <param name="mode" value="medium"/>  <!-- expect: stage 'p': parameter 'mode' (string): 'medium' is not one of fast|slow -->
  </stage>
  <stage name="q" type="testkit.counter" rate_hz="-5"/>  <!-- expect: stage 'q': attribute rate_hz: -5 is out of range [1e-09, 1e+09] -->
</graph>
