# `alight detect`: the pad in image files (docs/vision.md). It reads them through
# OpenCV's codecs, which the vision stages need not load.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
alight_add_tool(detect SOURCES detect_command.cpp debug_overlay.cpp
                LIBS landing_vision opencv_imgcodecs opencv_imgproc opencv_core nlohmann_json::nlohmann_json)
