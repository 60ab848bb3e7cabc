# `alight pad`: the pad as a printable SVG drawing (docs/camera.md).
alight_add_tool(pad SOURCES pad_command.cpp LIBS sim_camera_render CLI11::CLI11)
