<graph duration_s="1e300" dds_timing_hz="1e-12">  <!-- expect: graph: attribute duration_s: 1e+300 is out of range (0, 1e+09] --> <!-- expect: graph: attribute dds_timing_hz: 1e-12 is out of range [1e-09, 1e+09] -->
  <stage name="slow" type="testkit.counter" rate_hz="1e-12"/>  <!-- expect: stage 'slow': attribute rate_hz: 1e-12 is out of range [1e-09, 1e+09] -->
  <stage name="late" type="testkit.counter" rate_hz="10" sim_latency_ms="1e300"/>  <!-- expect: stage 'late': attribute sim_latency_ms: 1e+300 is out of range [0, 1e+12] -->
  <stage name="long" type="testkit.counter" rate_hz="10" sim_exec_ms="1e13" deadline_ms="1e300"/>  <!-- expect: stage 'long': attribute sim_exec_ms: 1e+13 is out of range [0, 1e+12] --> <!-- expect: stage 'long': attribute deadline_ms: 1e+300 is out of range (0, 1e+12] -->
</graph>
