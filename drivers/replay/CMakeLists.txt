# Replayed camera frames (docs/vision.md, "Replaying frames"): image files in,
# landing.Image out, so that the vision stages run on frames recorded from a
# real camera (or by vision.frame_writer) as they run in flight.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
alight_add_plugin(replay SOURCES src/replay_stage.cpp LIBS landing_core opencv_imgcodecs opencv_core
                  nlohmann_json::nlohmann_json)
