<graph>
  <stage name="bad" type="testkit.bad_declare" rate_hz="10"/>  <!-- expect: stage 'bad': type 'testkit.bad_declare' (plugin testkit) declares badly: port 'x' declared twice --> <!-- expect: declares badly: parameter 'gain': default 5 is out of range [0, 1] -->
</graph>
