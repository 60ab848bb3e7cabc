<?xml version="1.0"?>
<!-- The simulated world (docs/sim.md): the helicopter and its wind, the IMU's
     gyros and accelerometers, the pan/tilt unit and its camera, and a hover source that holds
     the vehicle 8 m up, 15 m south of the pad, facing it. The hover source reads
     the TRUE state: it stands in for the landing controller until that exists.
     Run it:  alight run graphs/sim_world.xml
     The paper's worst wind (30 km/h, gusts of 45 km/h), from the north: set
     world.wind_mean_kmh=30, world.turbulence_kmh=30, world.gust_kmh=45 and
     world.wind_from_deg=0 on the command line (set option, see alight run help). -->
<graph name="sim_world" clock="sim" duration_s="30" seed="1">
  <plugin name="sim"/>
  <plugin name="sim_camera"/>

  <!-- The gyro shares the world's thread so that it samples each new truth at
       once under the realtime clock too. -->
  <thread name="world"/>
  <thread name="sensors"/>

  <stage name="world" type="sim.world" rate_hz="200" deadline_ms="2" thread="world">
    <param name="position_n" value="-15, 0, -8"/>
    <param name="heading_deg" value="0"/>
    <!-- A light south-westerly breeze with its standard turbulence. -->
    <param name="wind_mean_kmh" value="10"/>
    <param name="wind_from_deg" value="225"/>
    <param name="gust_kmh" value="0"/>
    <param name="turbulence_kmh" value="10"/>
  </stage>

  <stage name="gyro" type="sim.imu" rate_hz="200" deadline_ms="2" thread="world">
    <param name="sensor" value="gyro"/>
  </stage>
  <stage name="accel" type="sim.imu" rate_hz="66" deadline_ms="5" thread="sensors">
    <param name="sensor" value="accel"/>
  </stage>

  <stage name="ptu" type="sim.ptu" rate_hz="100" deadline_ms="5" thread="sensors"/>

  <!-- The pan/tilt camera: 384x288 frames of the pad at 20 Hz (docs/camera.md). -->
  <thread name="camera"/>
  <stage name="camera" type="sim.camera" rate_hz="20" deadline_ms="20" thread="camera"/>

  <stage name="hover" type="sim.hover" rate_hz="50" deadline_ms="5" thread="world">
    <param name="target_n" value="-15, 0, -8"/>
    <param name="heading_deg" value="0"/>
    <param name="point_at_n" value="0, 0, 0"/>
  </stage>

  <connect from="world.truth" to="gyro.truth"/>
  <connect from="world.truth" to="accel.truth"/>
  <connect from="world.truth" to="hover.truth"/>
  <connect from="hover.command" to="world.command" delay="true"/>
  <connect from="hover.ptu_command" to="ptu.command"/>
  <connect from="world.truth" to="camera.truth"/>
  <connect from="ptu.state" to="camera.ptu"/>

  <!-- How old the truth is when a sensor samples it: at most one world period,
       plus run time (the accelerometer's 66 Hz does not divide the world's 200 Hz). -->
  <path name="truth_to_gyro" from="world" to="gyro" budget_ms="7"/>
  <path name="truth_to_accel" from="world" to="accel" budget_ms="7"/>
</graph>
