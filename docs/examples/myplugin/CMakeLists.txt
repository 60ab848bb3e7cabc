# A plugin of your own, built outside the alight tree against an installed alight:
#   cmake --install build/release --prefix /opt/alight        (in the alight tree)
#   cmake -S . -B build -DALIGHT_PREFIX=/opt/alight && cmake --build build
#   /opt/alight/bin/alight run mine.xml
cmake_minimum_required(VERSION 3.25)
project(myplugin LANGUAGES CXX)
set(ALIGHT_PREFIX "/usr/local" CACHE PATH "Where alight is installed")

add_library(myplugin MODULE my_stages.cpp)
set_target_properties(myplugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_features(myplugin PRIVATE cxx_std_20)
target_include_directories(myplugin PRIVATE ${ALIGHT_PREFIX}/include)
target_link_libraries(myplugin PRIVATE ${ALIGHT_PREFIX}/lib/libalight.so)
