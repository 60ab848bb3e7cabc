<?xml version="1.0"?>
<!-- alight on a helicopter with PX4 (docs/vehicle.md): the camera, vision, filter and landing
     controller of graphs/parts/vehicle_core.xml on the companion computer; the pad goes to
     the autopilot as LANDING_TARGET in its own local frame, which PX4's precision landing
     flies to. PX4's offboard attitude control is not driven (docs/mavlink.md, "Not yet"):
     the controller's commands and modes go to the ground station only, to compare.
     Run it:  alight run graphs/vehicle_px4.xml
     Check the wiring first:  alight mavlink - -serial /dev/ttyAMA0 - -baud 921600  (two dashes) -->
<graph name="vehicle_px4" clock="realtime">
  <include file="parts/vehicle_core.xml"/>

  <!-- The autopilot on its telemetry port (docs/vehicle.md), 921600 bit/s. -->
  <stage name="autopilot" type="mavlink.link" rate_hz="200" deadline_ms="5" thread="io">
    <param name="serial" value="/dev/ttyAMA0"/>
    <param name="baud" value="921600"/>
    <param name="target_frame" value="local_ned"/>
  </stage>

  <connect from="to_body.pose" to="autopilot.target" queue="4"/>
</graph>
