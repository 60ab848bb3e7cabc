# A plugin of your own, built outside the alight tree against an installed alight
# (docs/writing-a-stage.md). From the Debian package (alight-dev) nothing more is needed;
# from an install prefix, say where it is:
#   cmake --install build/release --prefix /opt/alight        (in the alight tree)
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/opt/alight && cmake --build build
#   /opt/alight/bin/alight run mine.xml
cmake_minimum_required(VERSION 3.25)
project(myplugin LANGUAGES CXX)
find_package(alight REQUIRED)

# A plugin is a module library named after it (myplugin.so, no "lib"), exporting
# only its descriptor; alight::framework brings the headers, libalight.so and C++20.
add_library(myplugin MODULE my_stages.cpp)
set_target_properties(myplugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(myplugin PRIVATE alight::framework)
