<graph name="mine" duration_s="5">
  <plugin_dir path="build"/>
  <plugin name="myplugin"/>
  <plugin name="tutorial"/>
  <stage name="source" type="tutorial.noisy_source" rate_hz="100">
    <param name="noise_std" value="0"/>
  </stage>
  <stage name="gain" type="myplugin.scale" trigger="in" deadline_ms="1">
    <param name="gain" value="1"/>
  </stage>
  <stage name="check" type="tutorial.checker" trigger="measured">
    <param name="max_rms" value="1e-12"/>
  </stage>
  <connect from="source.signal" to="gain.in" queue="8"/>
  <connect from="gain.out" to="check.measured" queue="8"/>
  <connect from="source.truth" to="check.truth" queue="8"/>
  <path name="end_to_end" from="source" to="check"/>
</graph>
