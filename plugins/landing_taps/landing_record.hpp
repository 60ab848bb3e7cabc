#pragma once
// The fields of every landing message, in order, for their record codecs
// (alight/record.hpp): one list that writes, reads and describes a recording's
// encoding. A field added to a message in messages.hpp and not here is not
// recorded; the round-trip test of every type (tests/recording) catches it.

#include <landing/messages.hpp>

namespace landing {

template <class Io>
void record_fields(Io& io, Image& m) {
  io(m.width, "width"), io(m.height, "height"), io(m.pixels, "pixels");
  io(m.shutter_s, "shutter_s"), io(m.gain, "gain"), io(m.frame, "frame");
}

template <class Io>
void record_fields(Io& io, ImuSample& m) {
  io(m.has_gyro, "has_gyro"), io(m.has_accel, "has_accel"), io(m.gyro_b, "gyro_b"),
      io(m.accel_b, "accel_b");
}

template <class Io>
void record_fields(Io& io, VehicleTruth& m) {
  io(m.p_n, "p_n"), io(m.v_n, "v_n"), io(m.q_n_b.coeffs(), "q_n_b"), io(m.omega_b, "omega_b");
  io(m.accel_n, "accel_n"), io(m.specific_force_b, "specific_force_b"), io(m.wind_n, "wind_n");
  io(m.on_ground, "on_ground"), io(m.contact_force_n, "contact_force_n"),
      io(m.throttle, "throttle");
  io(m.engine_on, "engine_on");
}

template <class Io>
void record_fields(Io& io, PtuState& m) {
  io(m.pan_rad, "pan_rad"), io(m.tilt_rad, "tilt_rad");
  io(m.pan_rate_rad_s, "pan_rate_rad_s"), io(m.tilt_rate_rad_s, "tilt_rate_rad_s");
}

template <class Io>
void record_fields(Io& io, PtuCommand& m) {
  io(m.pan_rad, "pan_rad"), io(m.tilt_rad, "tilt_rad");
}

template <class Io>
void record_fields(Io& io, ExposureCommand& m) {
  io(m.shutter_s, "shutter_s"), io(m.gain, "gain");
}

template <class Io>
void record_fields(Io& io, ControlCommand& m) {
  io(m.pitch_rad, "pitch_rad"), io(m.roll_rad, "roll_rad"), io(m.yaw_rate_rad_s, "yaw_rate_rad_s");
  io(m.vz_mps, "vz_mps"), io(m.throttle, "throttle"), io(m.engine_on, "engine_on");
}

template <class Io>
void record_fields(Io& io, PadDetection& m) {
  io(m.found, "found"), io(m.triplet, "triplet"), io(m.ellipses, "ellipses"),
      io(m.rvec_c_p, "rvec_c_p");
  io(m.t_c_p, "t_c_p"), io(m.covariance, "covariance"), io(m.rms_px, "rms_px"),
      io(m.center_px, "center_px");
  io(m.background, "background"), io(m.threshold, "threshold"), io(m.shutter_s, "shutter_s"),
      io(m.gain, "gain");
}

template <class Io>
void record_fields(Io& io, VisionPose& m) {
  io(m.valid, "valid"), io(m.p_n, "p_n"), io(m.q_n_b.coeffs(), "q_n_b"), io(m.cov_p, "cov_p");
  io(m.cov_att, "cov_att");
}

template <class Io>
void record_fields(Io& io, NavState& m) {
  io(m.valid, "valid"), io(m.p_n, "p_n"), io(m.v_n, "v_n"), io(m.q_n_b.coeffs(), "q_n_b");
  io(m.accel_bias_b, "accel_bias_b"), io(m.cov_p, "cov_p"), io(m.cov_v, "cov_v"),
      io(m.cov_att, "cov_att");
  io(m.blackout_s, "blackout_s"), io(m.nis, "nis"), io(m.updates, "updates"),
      io(m.rejected, "rejected");
}

template <class Io>
void record_fields(Io& io, LandingStatus& m) {
  io(m.mode, "mode"), io(m.target_n, "target_n"), io(m.target_heading_rad, "target_heading_rad");
  io(m.touched_down, "touched_down");
}

}  // namespace landing
