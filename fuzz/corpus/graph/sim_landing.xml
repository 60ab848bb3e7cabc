<?xml version="1.0"?>
<!-- The main job: the whole landing system of the paper, flying in the simulated
     world from 15 m out and 8 m up to shut-off on the pad.
     Run it:  alight run graphs/sim_landing.xml
              alight run graphs/sim_landing.xml --report r.json - -set world.wind_mean_kmh=20  (two dashes) -->
<graph name="sim_landing" clock="sim" duration_s="300" seed="1">
  <thread name="world"/>
  <thread name="vision"/>
  <thread name="nav"/>

  <!-- The world: vehicle in wind, IMU, pan/tilt unit, camera. -->
  <stage name="world" type="sim.world" rate_hz="200" deadline_ms="2" thread="world">
    <param name="position_n" value="-15, 0, -8"/>
    <param name="heading_deg" value="0"/>
  </stage>
  <stage name="gyro" type="sim.imu" rate_hz="200" thread="world"><param name="sensor" value="gyro"/></stage>
  <stage name="accel" type="sim.imu" rate_hz="66" thread="world"><param name="sensor" value="accel"/></stage>
  <stage name="ptu" type="sim.ptu" rate_hz="100" thread="world"/>
  <stage name="camera" type="sim.camera" rate_hz="20" deadline_ms="20" thread="vision"/>

  <!-- Vision (section 2): pad, pose, vehicle pose; exposure and pan/tilt control. -->
  <stage name="detector" type="vision.detector" trigger="image" deadline_ms="50" sim_latency_ms="110" thread="vision"/>
  <stage name="to_body" type="vision.to_body" trigger="detection" thread="vision"/>
  <stage name="exposure" type="exposure.control" trigger="detection" thread="vision"/>
  <stage name="ptu_control" type="ptu.control" trigger="detection" thread="vision"/>
  <stage name="gate" type="control.vision_gate" trigger="in" thread="nav"/>

  <!-- Fusion (section 3) and control (section 4). -->
  <stage name="nav" type="nav.filter" rate_hz="50" deadline_ms="5" thread="nav"/>
  <stage name="control" type="control.landing" rate_hz="50" deadline_ms="5" thread="nav"/>

  <!-- Judging and recording (use the truth; nothing above does). -->
  <stage name="judge" type="control.landing_report" trigger="truth" thread="world"/>
  <stage name="recorder" type="control.flight_recorder" rate_hz="20" thread="world"/>

  <connect from="world.truth" to="gyro.truth"/>
  <connect from="world.truth" to="accel.truth"/>
  <connect from="world.truth" to="camera.truth"/>
  <connect from="ptu.state" to="camera.ptu"/>
  <connect from="exposure.command" to="camera.exposure" delay="true"/>
  <connect from="camera.image" to="detector.image" queue="2" full="drop_oldest"/>
  <connect from="detector.detection" to="to_body.detection" queue="4"/>
  <connect from="ptu.state" to="to_body.ptu" queue="64"/>
  <connect from="detector.detection" to="exposure.detection"/>
  <connect from="detector.detection" to="ptu_control.detection"/>
  <connect from="ptu.state" to="ptu_control.ptu"/>
  <connect from="ptu_control.command" to="ptu.command" delay="true"/>
  <connect from="to_body.pose" to="gate.in" queue="4"/>
  <connect from="gyro.imu" to="nav.gyro" queue="16"/>
  <connect from="accel.imu" to="nav.accel" queue="8"/>
  <connect from="gate.out" to="nav.vision" queue="8"/>
  <connect from="nav.state" to="control.nav"/>
  <connect from="control.command" to="world.command" delay="true"/>
  <connect from="control.status" to="gate.status" delay="true"/>
  <connect from="world.truth" to="judge.truth" queue="16"/>
  <connect from="control.status" to="judge.status"/>
  <connect from="world.truth" to="recorder.truth"/>
  <connect from="nav.state" to="recorder.nav"/>
  <connect from="control.status" to="recorder.status"/>
  <connect from="control.command" to="recorder.command"/>
  <connect from="gate.out" to="recorder.vision" queue="8"/>

  <path name="vision_latency" from="camera" to="nav" budget_ms="150"/>
  <path name="image_to_command" from="camera" to="control" budget_ms="200"/>
</graph>
