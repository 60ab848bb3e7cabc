<?xml version="1.0"?>
<!-- The tutorial pipeline (docs/writing-a-stage.md): a noisy sine, a low-pass
     filter, and two checkers that measure the RMS error before and after it.
     Run it:  alight run graphs/tutorial.xml
              alight run graphs/tutorial.xml --clock realtime --duration 3 -->
<graph name="tutorial" clock="sim" duration_s="10" seed="7">
  <plugin name="tutorial"/>

  <thread name="io"/>
  <thread name="work"/>

  <stage name="source" type="tutorial.noisy_source" rate_hz="200" deadline_ms="1" thread="io">
    <param name="amplitude" value="1.0"/>
    <param name="frequency_hz" value="0.2"/>
    <param name="noise_std" value="0.2"/>
  </stage>

  <stage name="filter" type="tutorial.lowpass" trigger="in" deadline_ms="1" thread="work">
    <param name="cutoff_hz" value="3"/>
  </stage>

  <stage name="check_raw" type="tutorial.checker" trigger="measured" thread="work"/>
  <stage name="check_filtered" type="tutorial.checker" trigger="measured" thread="work">
    <param name="max_rms" value="0.1"/>
  </stage>

  <connect from="source.signal" to="filter.in" queue="16" full="drop_oldest"/>
  <connect from="source.signal" to="check_raw.measured" queue="16"/>
  <connect from="source.truth" to="check_raw.truth" queue="16"/>
  <connect from="filter.out" to="check_filtered.measured" queue="16"/>
  <connect from="source.truth" to="check_filtered.truth" queue="16"/>

  <path name="sensing" from="source" to="check_filtered" budget_ms="2"/>
</graph>
