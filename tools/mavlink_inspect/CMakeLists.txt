# `alight mavlink`: what arrives on a MAVLink link (docs/mavlink.md).
alight_add_tool(mavlink_inspect SOURCES inspect_command.cpp LIBS mavlink_link CLI11::CLI11)
