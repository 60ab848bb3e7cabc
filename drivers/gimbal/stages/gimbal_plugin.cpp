// The `gimbal` plugin: pan/tilt hardware in the place of the simulated unit
// (sim.ptu's ports), for ptu.control to drive unchanged (docs/ptu.md).

#include "flir_ptu_stage.hpp"
#include "mavlink_gimbal_stage.hpp"

ALIGHT_PLUGIN("gimbal", "1.0",
              ALIGHT_STAGE(gimbal::MavlinkGimbalStage, "gimbal.mavlink",
                           "a MAVLink gimbal (gimbal protocol v2) as the pan/tilt unit"),
              ALIGHT_STAGE(gimbal::FlirPtuStage, "gimbal.flir_ptu",
                           "a FLIR (Directed Perception) pan/tilt unit on a serial line"))
