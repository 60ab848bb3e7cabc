<?xml version="1.0"?>
<!-- The landing with the vision system replaced by a stand-in that measures the
     TRUE pose with noise and the paper's 110 ms latency (sim.vision_pose): the
     navigation filter and the landing controller in the simulated world, at
     thousands of times real time. For studies of fusion and control; the main
     job, with camera and image processing, is graphs/sim_landing.xml.
     Run it:  alight run graphs/sim_landing_truth_vision.xml -->
<graph name="sim_landing_truth_vision" clock="sim" duration_s="300" seed="1">
  <stage name="world" type="sim.world" rate_hz="200" deadline_ms="2">
    <param name="position_n" value="-15, 0, -8"/>
    <param name="heading_deg" value="0"/>
  </stage>
  <stage name="gyro" type="sim.imu" rate_hz="200"><param name="sensor" value="gyro"/></stage>
  <stage name="accel" type="sim.imu" rate_hz="66"><param name="sensor" value="accel"/></stage>
  <stage name="vision" type="sim.vision_pose" rate_hz="20" sim_latency_ms="110"/>
  <stage name="gate" type="control.vision_gate" trigger="in"/>
  <stage name="nav" type="nav.filter" rate_hz="50" deadline_ms="5"/>
  <stage name="control" type="control.landing" rate_hz="50" deadline_ms="5"/>
  <stage name="judge" type="control.landing_report" trigger="truth"/>
  <stage name="recorder" type="control.flight_recorder" rate_hz="20"/>

  <connect from="world.truth" to="gyro.truth"/>
  <connect from="world.truth" to="accel.truth"/>
  <connect from="world.truth" to="vision.truth"/>
  <connect from="vision.pose" to="gate.in" queue="4"/>
  <connect from="control.status" to="gate.status" delay="true"/>
  <connect from="gyro.imu" to="nav.gyro" queue="16"/>
  <connect from="accel.imu" to="nav.accel" queue="8"/>
  <connect from="gate.out" to="nav.vision" queue="8"/>
  <connect from="nav.state" to="control.nav"/>
  <connect from="control.command" to="world.command" delay="true"/>
  <connect from="world.truth" to="judge.truth" queue="16"/>
  <connect from="control.status" to="judge.status"/>
  <connect from="world.truth" to="recorder.truth"/>
  <connect from="nav.state" to="recorder.nav"/>
  <connect from="control.status" to="recorder.status"/>
  <connect from="control.command" to="recorder.command"/>
  <connect from="gate.out" to="recorder.vision" queue="8"/>

  <path name="vision_to_nav" from="vision" to="nav"/>
  <path name="vision_to_command" from="vision" to="control"/>
</graph>
