<!-- A recorded video into the pad detector, one frame a run under the sim
     clock: replay_test.cpp plays a video of rendered pad frames through it.
       alight run tests/camera/video_detector.xml --set camera.file=/abs/flight.mkv -->
<graph name="video_detector" clock="sim" duration_s="3600">
  <plugin name="camera"/>
  <plugin name="vision"/>
  <stage name="camera" type="replay.video" rate_hz="10">
    <param name="file" value="flight.mkv"/>
  </stage>
  <stage name="detector" type="vision.detector" trigger="image"/>
  <connect from="camera.image" to="detector.image" queue="4"/>
</graph>
