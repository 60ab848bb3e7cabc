// The plugin `hil`: the far end of the hardware-in-the-loop rehearsal
// (docs/vehicle.md) — the simulated helicopter's autopilot and gimbal on
// MAVLink links, for a vehicle graph's mavlink.link and gimbal.mavlink.

#include "autopilot_stage.hpp"
#include "gimbal_device_stage.hpp"

ALIGHT_PLUGIN(
    "hil", "1.0",
    ALIGHT_STAGE(hil::AutopilotStage, "hil.autopilot",
                 "the simulated vehicle's autopilot on MAVLink (IMU, attitude, position out; "
                 "attitude targets in)"),
    ALIGHT_STAGE(hil::GimbalDeviceStage, "hil.gimbal",
                 "the simulated pan/tilt unit as a MAVLink gimbal device (gimbal protocol v2)"))
