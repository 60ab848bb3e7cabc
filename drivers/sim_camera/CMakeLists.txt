# The simulated pan/tilt camera (docs/camera.md): a renderer of the landing pad
# as a plain library (sim_camera_render: no framework types; tested and
# benchmarked directly) and the stage sim.camera over it. The commands
# `alight render` and `alight pad` are tools (tools/render, tools/pad).

add_library(sim_camera_render STATIC
  src/camera_pose.cpp
  src/exposure_model.cpp
  src/ground_texture.cpp
  src/helicopter_shadow.cpp
  src/image_effects.cpp
  src/motion_blur.cpp
  src/pad_renderer.cpp
  src/pad_svg.cpp
  src/ray_table.cpp
)
set_target_properties(sim_camera_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(sim_camera_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(JPEG REQUIRED)
target_link_libraries(sim_camera_render PUBLIC landing_core PRIVATE JPEG::JPEG)


alight_add_plugin(sim_camera SOURCES src/camera_stage.cpp LIBS sim_camera_render nlohmann_json::nlohmann_json)
# The hot loops call sqrt on values known to be non-negative; without errno
# handling the compiler may inline and vectorise them. They are also compiled
# for AVX2 and AVX-512 and chosen at load time (target_clones); without
# contraction into fused multiply-adds, every variant renders the same frames
# to the last bit, on any x86-64.
target_compile_options(sim_camera_render PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
