# `alight render`: one frame of the simulated camera from a pose (docs/camera.md).
alight_add_tool(render SOURCES render_command.cpp LIBS sim_camera_render CLI11::CLI11)
