// The `sim` plugin: the simulated world the landing system flies in (docs/sim.md).

#include "hover_stage.hpp"
#include "imu_stage.hpp"
#include "ptu_stage.hpp"
#include "vision_pose_stage.hpp"
#include "world_stage.hpp"

#include <alight/plugin.hpp>

ALIGHT_PLUGIN("sim", "1.0",
              ALIGHT_STAGE(sim::WorldStage, "sim.world",
                           "Simulated RMAX-class helicopter with its inner loop, skids and wind"),
              ALIGHT_STAGE(sim::ImuStage, "sim.imu",
                           "Gyro or accelerometer triad with tactical-grade MEMS errors"),
              ALIGHT_STAGE(sim::PtuStage, "sim.ptu",
                           "Stepper pan/tilt unit with limits, latency and resolution"),
              ALIGHT_STAGE(sim::HoverStage, "sim.hover",
                           "Position hold from the TRUE state (demos and tests only)"),
              ALIGHT_STAGE(sim::VisionPoseStage, "sim.vision_pose",
                           "Stand-in for the vision system: the TRUE pose with noise (tests, fast studies)"))
