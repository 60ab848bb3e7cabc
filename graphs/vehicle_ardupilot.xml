<?xml version="1.0"?>
<!-- alight on a helicopter with ArduPilot (docs/vehicle.md): the camera, vision, filter and
     landing controller of graphs/parts/vehicle_core.xml on the companion computer; the pad
     goes to the autopilot as LANDING_TARGET (body frame, PLND_TYPE = 1) and the controller's
     commands as SET_ATTITUDE_TARGET, which ArduPilot flies in Guided_NoGPS.
     Run it:  alight run graphs/vehicle_ardupilot.xml
     Check the wiring first:  alight mavlink - -serial /dev/ttyAMA0 - -baud 921600  (two dashes) -->
<graph name="vehicle_ardupilot" clock="realtime">
  <include file="parts/vehicle_core.xml"/>

  <!-- The autopilot on its telemetry port (docs/vehicle.md), 921600 bit/s. -->
  <stage name="autopilot" type="mavlink.link" rate_hz="200" deadline_ms="5" thread="io">
    <param name="serial" value="/dev/ttyAMA0"/>
    <param name="baud" value="921600"/>
  </stage>

  <connect from="to_body.pose" to="autopilot.target" queue="4"/>
  <!-- The loop through the autopilot (its IMU into the filter) closes here, a run later. -->
  <connect from="control.command" to="autopilot.command" queue="4" delay="true"/>
</graph>
