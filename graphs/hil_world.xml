<?xml version="1.0"?>
<!-- The simulated world of the hardware-in-the-loop rehearsal (docs/vehicle.md): the
     helicopter of graphs/sim_landing.xml, 15 m out and 8 m up, played to a vehicle graph
     (graphs/vehicle_ardupilot.xml) over real transports on this machine — its autopilot
     (hil.autopilot) and gimbal (hil.gimbal) on MAVLink over UDP, its camera's frames as an
     RTP stream over UDP (camera.stream) — and judged as sim_landing.xml is.
     Run both with:  alight hil graphs/vehicle_ardupilot.xml - -report r.json  (two dashes),
     which chooses the ports and sets them in both graphs. -->
<graph name="hil_world" clock="realtime" duration_s="300" seed="1">
  <plugin name="sim"/>
  <plugin name="sim_camera"/>
  <plugin name="camera"/>
  <plugin name="hil"/>
  <plugin name="control"/>

  <thread name="world"/>
  <thread name="camera"/>

  <stage name="world" type="sim.world" rate_hz="200" deadline_ms="2" thread="world">
    <param name="position_n" value="-15, 0, -8"/>
    <param name="heading_deg" value="0"/>
  </stage>
  <!-- The autopilot's IMU: gyros and accelerometers both at 200 Hz, one HIGHRES_IMU a sample. -->
  <stage name="gyro" type="sim.imu" rate_hz="200" thread="world"><param name="sensor" value="gyro"/></stage>
  <stage name="accel" type="sim.imu" rate_hz="200" thread="world"><param name="sensor" value="accel"/></stage>
  <stage name="ptu" type="sim.ptu" rate_hz="100" thread="world"/>
  <stage name="camera" type="sim.camera" rate_hz="20" deadline_ms="20" thread="camera"/>

  <!-- The transports. Without alight hil they bind the loopback addresses below and
       send only to the loopback peers named. -->
  <stage name="autopilot" type="hil.autopilot" rate_hz="200" thread="world">
    <param name="bind" value="127.0.0.1:14550"/>
    <param name="remote" value="127.0.0.1:14540"/>
  </stage>
  <stage name="gimbal" type="hil.gimbal" rate_hz="50" thread="world">
    <param name="bind" value="127.0.0.1:14551"/>
    <param name="remote" value="127.0.0.1:14600"/>
  </stage>
  <stage name="video" type="camera.stream" trigger="image" thread="camera">
    <param name="pipeline" value="videoconvert ! video/x-raw,format=I420 ! rtpvrawpay mtu=1400 ! udpsink host=127.0.0.1 port=5600 sync=false async=false"/>
  </stage>

  <!-- The judge, as in sim_landing.xml: the controller's mode is in the vehicle's process,
       so its status here is the autopilot's (shut off once it disarms on the ground). -->
  <stage name="judge" type="control.landing_report" trigger="truth" thread="world"/>

  <connect from="world.truth" to="gyro.truth"/>
  <connect from="world.truth" to="accel.truth"/>
  <connect from="world.truth" to="camera.truth"/>
  <connect from="world.truth" to="autopilot.truth"/>
  <connect from="gyro.imu" to="autopilot.gyro" queue="16"/>
  <connect from="accel.imu" to="autopilot.accel" queue="16"/>
  <connect from="autopilot.command" to="world.command" delay="true"/>
  <connect from="ptu.state" to="camera.ptu"/>
  <connect from="ptu.state" to="gimbal.state"/>
  <connect from="gimbal.command" to="ptu.command" delay="true"/>
  <connect from="camera.image" to="video.image" queue="2" full="drop_oldest"/>
  <connect from="world.truth" to="judge.truth" queue="16"/>
  <connect from="autopilot.status" to="judge.status"/>

  <path name="exposure_to_stream" from="camera" to="video" budget_ms="30"/>
</graph>
