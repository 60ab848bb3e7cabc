<?xml version="1.0"?>
<!-- What both vehicle graphs share (graphs/vehicle_ardupilot.xml, graphs/vehicle_px4.xml;
     docs/vehicle.md): the camera on its pan/tilt gimbal, the vision,
     exposure and pan/tilt control, the navigation filter on the autopilot's IMU and the
     landing controller. Not a graph to run alone: each vehicle graph includes it, declares
     the link to its autopilot (stage "autopilot") and wires the link's inputs as its
     autopilot takes them. -->
<graph name="vehicle_core" clock="realtime">
  <plugin name="camera"/>
  <plugin name="mavlink"/>
  <plugin name="gimbal"/>
  <plugin name="vision"/>
  <plugin name="exposure"/>
  <plugin name="ptu"/>
  <plugin name="nav"/>
  <plugin name="control"/>

  <!-- The links share a thread; vision and navigation each have their own, as in
       graphs/sim_landing.xml. -->
  <thread name="io"/>
  <thread name="vision"/>
  <thread name="nav"/>

  <!-- The autopilot's link, a mavlink.link stage named "autopilot", is each vehicle graph's
       own: its HIGHRES_IMU stream feeds the filter here. -->

  <!-- The camera's gimbal, a MAVLink gimbal device (protocol v2) on its own port
       (docs/ptu.md); gimbal.flir_ptu takes its place for a FLIR PTU. -->
  <stage name="ptu" type="gimbal.mavlink" rate_hz="100" deadline_ms="5" thread="io" on_error="continue">
    <param name="serial" value="/dev/ttyUSB0"/>
    <param name="baud" value="115200"/>
  </stage>

  <!-- The camera: 384x288 grey at 20 Hz from a V4L2 device (docs/camera-capture.md). Its
       calibration goes to camera.camera_file, detector.camera_file and
       ptu_control.camera_file (docs/vehicle.md); empty: the default camera. -->
  <stage name="camera" type="camera.gstreamer" rate_hz="100" deadline_ms="10" thread="vision" on_error="continue">
    <param name="pipeline" value="v4l2src device=/dev/video0 ! video/x-raw,width=384,height=288,framerate=20/1"/>
  </stage>

  <!-- Vision, exposure and pan/tilt control, as in graphs/sim_landing.xml. A stage that
       throws is disabled, not the flight stopped (docs/faults.md). -->
  <stage name="detector" type="vision.detector" trigger="image" deadline_ms="50" thread="vision" on_fault="disable"/>
  <stage name="to_body" type="vision.to_body" trigger="detection" thread="vision" on_fault="disable"/>
  <stage name="exposure" type="exposure.control" trigger="detection" thread="vision" on_fault="disable"/>
  <stage name="ptu_control" type="ptu.control" trigger="detection" thread="vision" on_fault="disable"/>
  <stage name="gate" type="control.vision_gate" trigger="in" thread="nav" on_fault="disable"/>

  <!-- The filter runs on the autopilot's IMU: gyros and accelerometers in one HIGHRES_IMU
       at the rate the autopilot streams it (200 Hz asked for, docs/vehicle.md). -->
  <stage name="nav" type="nav.filter" rate_hz="50" deadline_ms="5" thread="nav" on_fault="disable">
    <param name="gyro_rate_hz" value="200"/>
    <param name="accel_rate_hz" value="200"/>
  </stage>
  <stage name="control" type="control.landing" rate_hz="50" deadline_ms="5" thread="nav" on_fault="disable"/>

  <connect from="exposure.command" to="camera.exposure" delay="true"/>
  <connect from="camera.image" to="detector.image" queue="2" full="drop_oldest"/>
  <connect from="detector.detection" to="to_body.detection" queue="4"/>
  <connect from="ptu.state" to="to_body.ptu" queue="64"/>
  <connect from="detector.detection" to="exposure.detection"/>
  <connect from="detector.detection" to="ptu_control.detection"/>
  <connect from="ptu.state" to="ptu_control.ptu"/>
  <connect from="ptu_control.command" to="ptu.command" delay="true"/>
  <connect from="to_body.pose" to="gate.in" queue="4"/>
  <connect from="autopilot.imu" to="nav.gyro" queue="64"/>
  <connect from="autopilot.imu" to="nav.accel" queue="64"/>
  <connect from="gate.out" to="nav.vision" queue="8"/>
  <connect from="nav.state" to="control.nav"/>
  <connect from="control.status" to="gate.status" delay="true"/>

  <!-- For the ground station (docs/ground.md): what the vehicle sees, believes and does. -->
  <tap port="nav.state" topic="rt/landing/nav_state" rate_hz="20"/>
  <tap port="detector.detection" topic="rt/landing/detection"/>
  <tap port="to_body.pose" topic="rt/landing/vision_pose"/>
  <tap port="ptu.state" topic="rt/landing/ptu" rate_hz="20"/>
  <tap port="control.command" topic="rt/landing/command" rate_hz="20"/>
  <tap port="control.status" topic="rt/landing/status" qos="events"/>
  <tap port="camera.image" topic="rt/landing/image" rate_hz="2" queue="4"/>

  <path name="vision_latency" from="camera" to="nav" budget_ms="150"/>
  <path name="imu_age" from="autopilot" to="nav" budget_ms="40"/>
  <path name="image_to_command" from="camera" to="control" budget_ms="200"/>
</graph>
