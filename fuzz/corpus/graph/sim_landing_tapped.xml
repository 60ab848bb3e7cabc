<?xml version="1.0"?>
<!-- The main job in real time, with its state tapped for a ground station
     (docs/ground.md): the landing of graphs/sim_landing.xml as it happens.
     Onboard:  alight run graphs/sim_landing_tapped.xml
     Ground:   alight-ground echo rt/landing/status
               alight-ground record flight.mcap     (open it in Foxglove)
               alight-ground foxglove               (live, in the Foxglove app) -->
<graph name="sim_landing_tapped" clock="realtime">
  <include file="sim_landing.xml"/>
  <tap port="world.truth" topic="rt/landing/truth" rate_hz="20"/>
  <tap port="nav.state" topic="rt/landing/nav_state" rate_hz="20"/>
  <tap port="detector.detection" topic="rt/landing/detection"/>
  <tap port="to_body.pose" topic="rt/landing/vision_pose"/>
  <tap port="ptu.state" topic="rt/landing/ptu" rate_hz="20"/>
  <tap port="control.command" topic="rt/landing/command" rate_hz="20"/>
  <tap port="control.status" topic="rt/landing/status" qos="events"/>
  <tap port="camera.image" topic="rt/landing/image" rate_hz="2" queue="4"/>
</graph>
