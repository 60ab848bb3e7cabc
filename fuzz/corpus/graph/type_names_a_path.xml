<graph>
  <stage name="a" type="../../../../../../usr/lib/x86_64-linux-gnu/libz.stage" rate_hz="1"/>
  <plugin name="../../../../../../usr/lib/x86_64-linux-gnu/libz"/>
</graph>
