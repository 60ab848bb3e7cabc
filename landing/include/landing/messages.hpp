#pragma once
/// The messages the landing system's stages exchange. Every field carries its
/// unit and frame. Frames (see DESIGN.md): `n` local NED with its origin at the
/// pad centre; `b` body FRD; `c` camera as OpenCV (x right, y down, z forward);
/// `p` pad (PAD.md: z up out of the printed face). `q_n_b` rotates body
/// coordinates into navigation coordinates. Stamps are measurement times of the
/// run's clock; an image is stamped with the middle of its exposure.

#include <alight/message.hpp>

#include <landing/mode.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace landing {

/// An 8-bit grey image, row-major, `width` bytes a row.
struct Image {
  static constexpr std::string_view kType = "landing.Image";
  alight::Header header;         ///< stamp: middle of the exposure
  int width = 0, height = 0;     ///< [px]
  std::vector<uint8_t> pixels;   ///< width * height grey levels
  double shutter_s = 0;          ///< exposure time used [s]
  double gain = 1;               ///< iris/gain factor used [1]
  uint64_t frame = 0;            ///< frame counter of the camera
};

/// One IMU sample: gyro and/or accelerometer, each valid when its flag says so
/// (gyros and accelerometers run at their own rates).
struct ImuSample {
  static constexpr std::string_view kType = "landing.ImuSample";
  alight::Header header;
  bool has_gyro = false, has_accel = false;
  Eigen::Vector3d gyro_b = Eigen::Vector3d::Zero();   ///< angular rate, body FRD [rad/s]
  Eigen::Vector3d accel_b = Eigen::Vector3d::Zero();  ///< specific force, body FRD [m/s²]
};

/// Ground truth of the simulated vehicle (never used by estimators, only by
/// sensors and evaluation).
struct VehicleTruth {
  static constexpr std::string_view kType = "landing.VehicleTruth";
  alight::Header header;
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();  ///< body origin position, NED from the pad centre [m]
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();  ///< velocity, NED [m/s]
  Eigen::Quaterniond q_n_b = Eigen::Quaterniond::Identity();  ///< attitude: body → NED
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();          ///< angular rate, body [rad/s]
  Eigen::Vector3d accel_n = Eigen::Vector3d::Zero();          ///< acceleration, NED [m/s²]
  Eigen::Vector3d specific_force_b = Eigen::Vector3d::Zero(); ///< what an ideal accelerometer reads [m/s²]
  Eigen::Vector3d wind_n = Eigen::Vector3d::Zero();           ///< air velocity at the vehicle, NED [m/s]
  bool on_ground = false;        ///< skids in contact
  double contact_force_n = 0;    ///< ground reaction [N]
  double throttle = 1;           ///< collective/throttle fraction [0..1]
  bool engine_on = true;
};

/// Pan/tilt unit angles as measured, at `header.stamp`.
struct PtuState {
  static constexpr std::string_view kType = "landing.PtuState";
  alight::Header header;
  double pan_rad = 0;        ///< about body z (down), 0 = forward, positive to the right
  double tilt_rad = 0;       ///< 0 = optical axis forward, +π/2 = straight down
  double pan_rate_rad_s = 0;
  double tilt_rate_rad_s = 0;
};

/// Where the pan/tilt unit is told to point.
struct PtuCommand {
  static constexpr std::string_view kType = "landing.PtuCommand";
  alight::Header header;
  double pan_rad = 0;
  double tilt_rad = 0;
};

/// Camera exposure settings to apply from the next frame on.
struct ExposureCommand {
  static constexpr std::string_view kType = "landing.ExposureCommand";
  alight::Header header;
  double shutter_s = 0.004;  ///< [s]
  double gain = 1;           ///< iris/gain factor [1]
};

/// The inner-loop commands of the paper's equation 6, for the attitude
/// controller, and the engine.
struct ControlCommand {
  static constexpr std::string_view kType = "landing.ControlCommand";
  alight::Header header;
  double pitch_rad = 0;       ///< commanded pitch θ_C (nose up positive)
  double roll_rad = 0;        ///< commanded roll φ_C (right wing down positive)
  double yaw_rate_rad_s = 0;  ///< commanded yaw rate ω_C (clockwise seen from above positive)
  double vz_mps = 0;          ///< commanded vertical speed V_ZC, NED: positive down [m/s]
  double throttle = 1;        ///< throttle fraction [0..1]; ramped down at touch-down
  bool engine_on = true;
};

/// The landing pad as one frame of the vision system sees it.
struct PadDetection {
  static constexpr std::string_view kType = "landing.PadDetection";
  alight::Header header;        ///< stamp: the image's exposure
  bool found = false;
  int triplet = -1;             ///< the largest triplet identified
  int ellipses = 0;             ///< conics used in the pose
  Eigen::Vector3d rvec_c_p = Eigen::Vector3d::Zero();  ///< pad → camera rotation, Rodrigues [rad]
  Eigen::Vector3d t_c_p = Eigen::Vector3d::Zero();     ///< pad origin in camera frame [m]: x_c = R x_p + t
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  ///< of (rvec, t)
  double rms_px = 0;            ///< reprojection RMS [px]
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();  ///< the pad centre in the image [px]
  double background = 0;        ///< pad background grey level [0..255]
  double threshold = 0;         ///< binarisation threshold used [0..255]
  double shutter_s = 0;         ///< exposure time of the image [s] (copied from Image, for exposure control)
  double gain = 1;              ///< iris/gain factor of the image [1]
};

/// The vehicle pose measured by vision, in the navigation frame.
struct VisionPose {
  static constexpr std::string_view kType = "landing.VisionPose";
  alight::Header header;  ///< stamp: the image's exposure
  bool valid = false;
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();  ///< body origin, NED [m]
  Eigen::Quaterniond q_n_b = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d cov_p = Eigen::Matrix3d::Zero();    ///< of p_n [m²]
  Eigen::Matrix3d cov_att = Eigen::Matrix3d::Zero();  ///< of the attitude, small angles in n [rad²]
};

/// The navigation filter's estimate.
struct NavState {
  static constexpr std::string_view kType = "landing.NavState";
  alight::Header header;
  bool valid = false;
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Quaterniond q_n_b = Eigen::Quaterniond::Identity();
  Eigen::Vector3d accel_bias_b = Eigen::Vector3d::Zero();  ///< [m/s²]
  Eigen::Matrix3d cov_p = Eigen::Matrix3d::Zero();         ///< covariance of p_n [m²]
  Eigen::Matrix3d cov_v = Eigen::Matrix3d::Zero();         ///< covariance of v_n [m²/s²]
  Eigen::Matrix3d cov_att = Eigen::Matrix3d::Zero();       ///< covariance of the attitude error ψ (n) [rad²]
  double blackout_s = 0;  ///< time since the last accepted vision update, T_bo [s]
  double nis = 0;         ///< normalised innovation squared of the last vision update
  uint32_t updates = 0;   ///< vision updates accepted since (re)initialisation
  uint32_t rejected = 0;  ///< vision updates rejected by the consistency check
};

/// The landing controller's mode and what it aims at.
struct LandingStatus {
  static constexpr std::string_view kType = "landing.LandingStatus";
  alight::Header header;
  Mode mode = Mode::kReady;
  Eigen::Vector3d target_n = Eigen::Vector3d::Zero();  ///< the point being flown to, NED [m]
  double target_heading_rad = 0;
  bool touched_down = false;
};

}  // namespace landing
