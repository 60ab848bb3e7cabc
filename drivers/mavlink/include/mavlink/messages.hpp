#pragma once
/// The MAVLink messages alight speaks (the "common" message set), each a
/// plain struct with its Definition, pack() into the message's full payload
/// (returning the bytes it puts: the definition's length) and unpack() from a
/// payload, zeros read past its end (MAVLink 2 truncation). The static_asserts
/// hold each Definition to the CRC_EXTRA the protocol publishes for it.

#include <mavlink/codec.hpp>

#include <array>
#include <cstdint>

namespace mavlink {

// Enum values used here (common.xml).
inline constexpr uint8_t kFrameLocalNed = 1;            ///< MAV_FRAME_LOCAL_NED
inline constexpr uint8_t kFrameBodyFrd = 12;            ///< MAV_FRAME_BODY_FRD
inline constexpr uint8_t kTypeOnboardController = 18;   ///< MAV_TYPE_ONBOARD_CONTROLLER
inline constexpr uint8_t kAutopilotInvalid = 8;         ///< MAV_AUTOPILOT_INVALID: not an autopilot
inline constexpr uint8_t kStateActive = 4;              ///< MAV_STATE_ACTIVE
inline constexpr uint8_t kComponentOnboardComputer = 191;  ///< MAV_COMP_ID_ONBOARD_COMPUTER
inline constexpr uint8_t kTargetVisionFiducial = 2;     ///< LANDING_TARGET_TYPE_VISION_FIDUCIAL
inline constexpr uint8_t kComponentGimbal = 154;        ///< MAV_COMP_ID_GIMBAL

/// HEARTBEAT (#0): who a component is and that it is alive.
struct Heartbeat {
  static constexpr Field kFields[] = {{"uint32_t", "custom_mode"}, {"uint8_t", "type"},
                                      {"uint8_t", "autopilot"},    {"uint8_t", "base_mode"},
                                      {"uint8_t", "system_status"}, {"uint8_t", "mavlink_version"}};
  static constexpr Definition kDefinition{0, "HEARTBEAT", kFields, 9, 9};

  uint32_t custom_mode = 0;
  uint8_t type = 0, autopilot = 0, base_mode = 0, system_status = 0, mavlink_version = 3;

  size_t pack(std::span<uint8_t> p) const {
    return Writer(p)
        .put(custom_mode)
        .put(type)
        .put(autopilot)
        .put(base_mode)
        .put(system_status)
        .put(mavlink_version)
        .size();
  }
  static Heartbeat unpack(std::span<const uint8_t> p) {
    Reader r(p);
    Heartbeat m;
    m.custom_mode = r.get<uint32_t>();
    m.type = r.get<uint8_t>();
    m.autopilot = r.get<uint8_t>();
    m.base_mode = r.get<uint8_t>();
    m.system_status = r.get<uint8_t>();
    m.mavlink_version = r.get<uint8_t>();
    return m;
  }
};
static_assert(crc_extra(Heartbeat::kDefinition) == 50);

/// ATTITUDE (#30): the autopilot's attitude estimate, Euler angles (ZYX) of
/// the body (FRD) in its local NED frame.
struct Attitude {
  static constexpr Field kFields[] = {{"uint32_t", "time_boot_ms"}, {"float", "roll"},
                                      {"float", "pitch"},           {"float", "yaw"},
                                      {"float", "rollspeed"},       {"float", "pitchspeed"},
                                      {"float", "yawspeed"}};
  static constexpr Definition kDefinition{30, "ATTITUDE", kFields, 28, 28};

  uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0;                    ///< [rad]
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;     ///< [rad/s]

  size_t pack(std::span<uint8_t> p) const {
    return Writer(p)
        .put(time_boot_ms)
        .put(roll)
        .put(pitch)
        .put(yaw)
        .put(rollspeed)
        .put(pitchspeed)
        .put(yawspeed)
        .size();
  }
  static Attitude unpack(std::span<const uint8_t> p) {
    Reader r(p);
    Attitude m;
    m.time_boot_ms = r.get<uint32_t>();
    for (float* v : {&m.roll, &m.pitch, &m.yaw, &m.rollspeed, &m.pitchspeed, &m.yawspeed})
      *v = r.get<float>();
    return m;
  }
};
static_assert(crc_extra(Attitude::kDefinition) == 39);

/// LOCAL_POSITION_NED (#32): the autopilot's position and velocity in its
/// local NED frame (from its EKF origin).
struct LocalPositionNed {
  static constexpr Field kFields[] = {{"uint32_t", "time_boot_ms"}, {"float", "x"},  {"float", "y"},
                                      {"float", "z"},               {"float", "vx"}, {"float", "vy"},
                                      {"float", "vz"}};
  static constexpr Definition kDefinition{32, "LOCAL_POSITION_NED", kFields, 28, 28};

  uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;     ///< [m]
  float vx = 0, vy = 0, vz = 0;  ///< [m/s]

  size_t pack(std::span<uint8_t> p) const {
    return Writer(p).put(time_boot_ms).put(x).put(y).put(z).put(vx).put(vy).put(vz).size();
  }
  static LocalPositionNed unpack(std::span<const uint8_t> p) {
    Reader r(p);
    LocalPositionNed m;
    m.time_boot_ms = r.get<uint32_t>();
    for (float* v : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz}) *v = r.get<float>();
    return m;
  }
};
static_assert(crc_extra(LocalPositionNed::kDefinition) == 185);

/// HIGHRES_IMU (#105): the IMU in SI units, body frame (FRD).
struct HighresImu {
  static constexpr Field kFields[] = {
      {"uint64_t", "time_usec"},   {"float", "xacc"},          {"float", "yacc"},
      {"float", "zacc"},           {"float", "xgyro"},         {"float", "ygyro"},
      {"float", "zgyro"},          {"float", "xmag"},          {"float", "ymag"},
      {"float", "zmag"},           {"float", "abs_pressure"},  {"float", "diff_pressure"},
      {"float", "pressure_alt"},   {"float", "temperature"},   {"uint16_t", "fields_updated"}};
  static constexpr Definition kDefinition{105, "HIGHRES_IMU", kFields, 62, 63};
  /// fields_updated bits (HIGHRES_IMU_UPDATED_FLAGS): accelerometer x, y, z; gyro x, y, z.
  static constexpr uint16_t kAccel = 0x7, kGyro = 0x38;

  uint64_t time_usec = 0;                  ///< [µs] since the sender's boot (or Unix epoch)
  std::array<float, 3> acc{}, gyro{}, mag{};  ///< [m/s²], [rad/s], [gauss]
  float abs_pressure = 0, diff_pressure = 0, pressure_alt = 0, temperature = 0;  ///< [hPa], [hPa], [m], [°C]
  uint16_t fields_updated = 0;
  uint8_t imu = 0;  ///< extension: which IMU (0: the first)

  size_t pack(std::span<uint8_t> p) const {
    Writer w(p);
    w.put(time_usec);
    for (const auto* v : {&acc, &gyro, &mag})
      for (const float x : *v) w.put(x);
    w.put(abs_pressure).put(diff_pressure).put(pressure_alt).put(temperature).put(fields_updated);
    return w.put(imu).size();
  }
  static HighresImu unpack(std::span<const uint8_t> p) {
    Reader r(p);
    HighresImu m;
    m.time_usec = r.get<uint64_t>();
    for (auto* v : {&m.acc, &m.gyro, &m.mag})
      for (float& x : *v) x = r.get<float>();
    m.abs_pressure = r.get<float>();
    m.diff_pressure = r.get<float>();
    m.pressure_alt = r.get<float>();
    m.temperature = r.get<float>();
    m.fields_updated = r.get<uint16_t>();
    m.imu = r.get<uint8_t>();
    return m;
  }
};
static_assert(crc_extra(HighresImu::kDefinition) == 93);

/// SET_ATTITUDE_TARGET (#82): an attitude (body FRD in local NED) and a
/// thrust for the autopilot's attitude controller (ArduPilot Copter: Guided
/// and Guided_NoGPS; thrust as a climb rate by default, 0.5 holding height).
struct SetAttitudeTarget {
  static constexpr Field kFields[] = {
      {"uint32_t", "time_boot_ms"},   {"float", "q", 4},          {"float", "body_roll_rate"},
      {"float", "body_pitch_rate"},   {"float", "body_yaw_rate"}, {"float", "thrust"},
      {"uint8_t", "target_system"},   {"uint8_t", "target_component"}, {"uint8_t", "type_mask"}};
  static constexpr Definition kDefinition{82, "SET_ATTITUDE_TARGET", kFields, 39, 51};
  /// type_mask bits: the fields to ignore.
  static constexpr uint8_t kIgnoreBodyRates = 0x07, kIgnoreThrust = 0x40, kIgnoreAttitude = 0x80;

  uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1, 0, 0, 0};  ///< w x y z
  float body_roll_rate = 0, body_pitch_rate = 0, body_yaw_rate = 0;  ///< [rad/s]
  float thrust = 0.5f;
  uint8_t target_system = 0, target_component = 0, type_mask = 0;
  std::array<float, 3> thrust_body{};  ///< extension

  size_t pack(std::span<uint8_t> p) const {
    Writer w(p);
    w.put(time_boot_ms);
    for (const float c : q) w.put(c);
    w.put(body_roll_rate).put(body_pitch_rate).put(body_yaw_rate).put(thrust);
    w.put(target_system).put(target_component).put(type_mask);
    for (const float c : thrust_body) w.put(c);
    return w.size();
  }
  static SetAttitudeTarget unpack(std::span<const uint8_t> p) {
    Reader r(p);
    SetAttitudeTarget m;
    m.time_boot_ms = r.get<uint32_t>();
    for (float& c : m.q) c = r.get<float>();
    m.body_roll_rate = r.get<float>();
    m.body_pitch_rate = r.get<float>();
    m.body_yaw_rate = r.get<float>();
    m.thrust = r.get<float>();
    m.target_system = r.get<uint8_t>();
    m.target_component = r.get<uint8_t>();
    m.type_mask = r.get<uint8_t>();
    for (float& c : m.thrust_body) c = r.get<float>();
    return m;
  }
};
static_assert(crc_extra(SetAttitudeTarget::kDefinition) == 49);

/// LANDING_TARGET (#149): where the landing target is, seen from the vehicle.
/// With position_valid, (x, y, z) is the target in `frame` [m] and `distance`
/// its range; angle_x, angle_y its angular offset from the image centre [rad].
struct LandingTarget {
  static constexpr Field kFields[] = {{"uint64_t", "time_usec"}, {"float", "angle_x"},
                                      {"float", "angle_y"},      {"float", "distance"},
                                      {"float", "size_x"},       {"float", "size_y"},
                                      {"uint8_t", "target_num"}, {"uint8_t", "frame"}};
  static constexpr Definition kDefinition{149, "LANDING_TARGET", kFields, 30, 60};

  uint64_t time_usec = 0;
  float angle_x = 0, angle_y = 0, distance = 0, size_x = 0, size_y = 0;
  uint8_t target_num = 0, frame = 0;
  // Extensions (MAVLink 2).
  float x = 0, y = 0, z = 0;
  std::array<float, 4> q{1, 0, 0, 0};  ///< target orientation in `frame`, w x y z
  uint8_t type = 0, position_valid = 0;

  size_t pack(std::span<uint8_t> p) const {
    Writer w(p);
    w.put(time_usec).put(angle_x).put(angle_y).put(distance).put(size_x).put(size_y);
    w.put(target_num).put(frame).put(x).put(y).put(z);
    for (const float c : q) w.put(c);
    return w.put(type).put(position_valid).size();
  }
  static LandingTarget unpack(std::span<const uint8_t> p) {
    Reader r(p);
    LandingTarget m;
    m.time_usec = r.get<uint64_t>();
    m.angle_x = r.get<float>();
    m.angle_y = r.get<float>();
    m.distance = r.get<float>();
    m.size_x = r.get<float>();
    m.size_y = r.get<float>();
    m.target_num = r.get<uint8_t>();
    m.frame = r.get<uint8_t>();
    m.x = r.get<float>();
    m.y = r.get<float>();
    m.z = r.get<float>();
    for (float& c : m.q) c = r.get<float>();
    m.type = r.get<uint8_t>();
    m.position_valid = r.get<uint8_t>();
    return m;
  }
};
static_assert(crc_extra(LandingTarget::kDefinition) == 200);

/// TIMESYNC (#111): a clock probe. A request has tc1 = 0 and the sender's
/// time in ts1; the answer carries ts1 back and the answerer's time in tc1,
/// both in ns. PX4 uses the answers to take a companion computer's stamps
/// (LANDING_TARGET's time_usec) onto its own clock; without them it uses the
/// arrival time.
struct Timesync {
  static constexpr Field kFields[] = {{"int64_t", "tc1"}, {"int64_t", "ts1"}};
  static constexpr Definition kDefinition{111, "TIMESYNC", kFields, 16, 18};

  int64_t tc1 = 0, ts1 = 0;  ///< [ns]
  uint8_t target_system = 0, target_component = 0;  ///< extensions; 0: broadcast

  size_t pack(std::span<uint8_t> p) const {
    return Writer(p).put(tc1).put(ts1).put(target_system).put(target_component).size();
  }
  static Timesync unpack(std::span<const uint8_t> p) {
    Reader r(p);
    Timesync m;
    m.tc1 = r.get<int64_t>();
    m.ts1 = r.get<int64_t>();
    m.target_system = r.get<uint8_t>();
    m.target_component = r.get<uint8_t>();
    return m;
  }
};
static_assert(crc_extra(Timesync::kDefinition) == 34);

/// GIMBAL_DEVICE_FLAGS (gimbal protocol v2).
inline constexpr uint16_t kGimbalRetract = 1, kGimbalNeutral = 2, kGimbalRollLock = 4,
                          kGimbalPitchLock = 8, kGimbalYawLock = 16, kGimbalYawInVehicleFrame = 32,
                          kGimbalYawInEarthFrame = 64;

/// GIMBAL_DEVICE_SET_ATTITUDE (#284): the attitude (and rates) a gimbal
/// device is to take, from its gimbal manager. With
/// GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME the yaw is from the vehicle's
/// heading; roll and pitch are from the horizon when their LOCK flags are
/// set (the stabilising default). NaN: a value to ignore.
struct GimbalDeviceSetAttitude {
  static constexpr Field kFields[] = {
      {"float", "q", 4},          {"float", "angular_velocity_x"}, {"float", "angular_velocity_y"},
      {"float", "angular_velocity_z"}, {"uint16_t", "flags"},      {"uint8_t", "target_system"},
      {"uint8_t", "target_component"}};
  static constexpr Definition kDefinition{284, "GIMBAL_DEVICE_SET_ATTITUDE", kFields, 32, 32};

  std::array<float, 4> q{1, 0, 0, 0};  ///< w x y z
  float angular_velocity_x = 0, angular_velocity_y = 0, angular_velocity_z = 0;  ///< [rad/s]
  uint16_t flags = 0;  ///< GIMBAL_DEVICE_FLAGS
  uint8_t target_system = 0, target_component = 0;

  size_t pack(std::span<uint8_t> p) const {
    Writer w(p);
    for (const float c : q) w.put(c);
    w.put(angular_velocity_x).put(angular_velocity_y).put(angular_velocity_z);
    return w.put(flags).put(target_system).put(target_component).size();
  }
  static GimbalDeviceSetAttitude unpack(std::span<const uint8_t> p) {
    Reader r(p);
    GimbalDeviceSetAttitude m;
    for (float& c : m.q) c = r.get<float>();
    m.angular_velocity_x = r.get<float>();
    m.angular_velocity_y = r.get<float>();
    m.angular_velocity_z = r.get<float>();
    m.flags = r.get<uint16_t>();
    m.target_system = r.get<uint8_t>();
    m.target_component = r.get<uint8_t>();
    return m;
  }
};
static_assert(crc_extra(GimbalDeviceSetAttitude::kDefinition) == 99);

/// GIMBAL_DEVICE_ATTITUDE_STATUS (#285): a gimbal device's attitude as it
/// measures it, in the frames its flags say (as GIMBAL_DEVICE_SET_ATTITUDE).
struct GimbalDeviceAttitudeStatus {
  static constexpr Field kFields[] = {
      {"uint32_t", "time_boot_ms"},    {"float", "q", 4},             {"float", "angular_velocity_x"},
      {"float", "angular_velocity_y"}, {"float", "angular_velocity_z"}, {"uint32_t", "failure_flags"},
      {"uint16_t", "flags"},           {"uint8_t", "target_system"},  {"uint8_t", "target_component"}};
  static constexpr Definition kDefinition{285, "GIMBAL_DEVICE_ATTITUDE_STATUS", kFields, 40, 49};

  uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1, 0, 0, 0};  ///< w x y z
  float angular_velocity_x = 0, angular_velocity_y = 0, angular_velocity_z = 0;  ///< [rad/s]
  uint32_t failure_flags = 0;  ///< GIMBAL_DEVICE_ERROR_FLAGS
  uint16_t flags = 0;          ///< GIMBAL_DEVICE_FLAGS
  uint8_t target_system = 0, target_component = 0;
  // Extensions.
  float delta_yaw = 0, delta_yaw_velocity = 0;  ///< [rad], [rad/s]: vehicle to earth frame
  uint8_t gimbal_device_id = 0;

  size_t pack(std::span<uint8_t> p) const {
    Writer w(p);
    w.put(time_boot_ms);
    for (const float c : q) w.put(c);
    w.put(angular_velocity_x).put(angular_velocity_y).put(angular_velocity_z);
    w.put(failure_flags).put(flags).put(target_system).put(target_component);
    return w.put(delta_yaw).put(delta_yaw_velocity).put(gimbal_device_id).size();
  }
  static GimbalDeviceAttitudeStatus unpack(std::span<const uint8_t> p) {
    Reader r(p);
    GimbalDeviceAttitudeStatus m;
    m.time_boot_ms = r.get<uint32_t>();
    for (float& c : m.q) c = r.get<float>();
    m.angular_velocity_x = r.get<float>();
    m.angular_velocity_y = r.get<float>();
    m.angular_velocity_z = r.get<float>();
    m.failure_flags = r.get<uint32_t>();
    m.flags = r.get<uint16_t>();
    m.target_system = r.get<uint8_t>();
    m.target_component = r.get<uint8_t>();
    m.delta_yaw = r.get<float>();
    m.delta_yaw_velocity = r.get<float>();
    m.gimbal_device_id = r.get<uint8_t>();
    return m;
  }
};
static_assert(crc_extra(GimbalDeviceAttitudeStatus::kDefinition) == 137);

/// A registry of the messages above.
inline Registry common_messages() {
  Registry r;
  r.add(Heartbeat::kDefinition);
  r.add(Attitude::kDefinition);
  r.add(LocalPositionNed::kDefinition);
  r.add(HighresImu::kDefinition);
  r.add(Timesync::kDefinition);
  r.add(SetAttitudeTarget::kDefinition);
  r.add(LandingTarget::kDefinition);
  r.add(GimbalDeviceSetAttitude::kDefinition);
  r.add(GimbalDeviceAttitudeStatus::kDefinition);
  return r;
}

/// A message packed and framed: the bytes to send.
template <typename Message>
size_t encode(const Message& m, uint8_t seq, uint8_t system, uint8_t component,
              std::array<uint8_t, kMaxFrame>& out) {
  std::array<uint8_t, 255> payload{};
  m.pack(std::span<uint8_t>(payload.data(), Message::kDefinition.length));
  return encode(Message::kDefinition, seq, system, component,
                std::span<const uint8_t>(payload.data(), Message::kDefinition.length), out);
}

}  // namespace mavlink
