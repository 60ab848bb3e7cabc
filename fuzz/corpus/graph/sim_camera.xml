<?xml version="1.0"?>
<!-- The simulated world with its camera (docs/sim.md, docs/camera.md): the
     helicopter hovers 8 m up, 15 m south of the pad, facing it; the hover source
     points the pan/tilt unit at the pad; the camera renders 384x288 frames at
     20 Hz from the vehicle's true pose and the measured pan/tilt angles.
     Run it:  alight run graphs/sim_camera.xml
     Snow and a low sun:  set camera.ground=snow and camera.sun_elevation_deg=15
     on the command line (set option, see alight run help). To watch the frames
     on the ground station, tap camera.image (docs/ground.md). -->
<graph name="sim_camera" clock="sim" duration_s="10" seed="1">
  <plugin name="sim"/>
  <plugin name="sim_camera"/>

  <thread name="world"/>
  <thread name="camera"/>

  <stage name="world" type="sim.world" rate_hz="200" deadline_ms="2" thread="world">
    <param name="position_n" value="-15, 0, -8"/>
    <param name="heading_deg" value="0"/>
    <param name="wind_mean_kmh" value="10"/>
    <param name="wind_from_deg" value="225"/>
    <param name="turbulence_kmh" value="10"/>
  </stage>

  <stage name="ptu" type="sim.ptu" rate_hz="100" deadline_ms="5" thread="world"/>

  <stage name="hover" type="sim.hover" rate_hz="50" deadline_ms="5" thread="world">
    <param name="target_n" value="-15, 0, -8"/>
    <param name="heading_deg" value="0"/>
    <param name="point_at_n" value="0, 0, 0"/>
  </stage>

  <!-- A frame takes 1-3 ms on one core (docs/camera.md). -->
  <stage name="camera" type="sim.camera" rate_hz="20" deadline_ms="20" thread="camera">
    <param name="ground" value="grass"/>
    <param name="sun_azimuth_deg" value="135"/>
    <param name="sun_elevation_deg" value="45"/>
  </stage>

  <connect from="world.truth" to="hover.truth"/>
  <connect from="hover.command" to="world.command" delay="true"/>
  <connect from="hover.ptu_command" to="ptu.command"/>
  <connect from="world.truth" to="camera.truth"/>
  <connect from="ptu.state" to="camera.ptu"/>
</graph>
