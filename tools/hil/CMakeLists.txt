# `alight hil`: the hardware-in-the-loop rehearsal, a world process and a vehicle process (docs/vehicle.md).
alight_add_tool(hil_rehearsal SOURCES hil_command.cpp LIBS camera_capture landing_core nlohmann_json::nlohmann_json CLI11::CLI11)
