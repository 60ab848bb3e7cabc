<?xml version="1.0"?>
<!-- The main job in real time with its state tapped (graphs/sim_landing_tapped.xml) and
     its gyro too: every standard message the landing publishes (sensor_msgs Imu and Image,
     geometry_msgs PoseWithCovarianceStamped, diagnostic_msgs on rt/alight/timing) beside
     the landing_msgs. What tests/ground records and tests/cyclone subscribes to. -->
<graph name="ground_interop" clock="realtime">
  <include file="../../graphs/sim_landing_tapped.xml"/>
  <tap port="gyro.imu" topic="rt/landing/imu" rate_hz="20"/>
</graph>
