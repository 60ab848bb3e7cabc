// A writer of another DDS implementation: Eclipse Cyclone DDS publishes sensor_msgs/Imu
// samples under ROS 2's type name on rt/cyclone/imu, as a ROS 2 node on rmw_cyclonedds
// would, for the ground tool to read: the other direction of cyclone_subscriber.cpp.
// Sample i: header.stamp {1000 + i, 0}, frame_id "cyclone", angular_velocity
// (i, -i, 0.5 i) rad/s, orientation_covariance[0] = -1, the rest 0.
//
//   cyclone_publisher --domain N --count C --rate-hz R
//
// It waits up to 10 s for a reader to match, then writes C samples at R Hz (best effort,
// volatile, as alight's telemetry) and prints the number written. Transport from
// CYCLONEDDS_URI. Exit status 0 when all were written, 1 otherwise, 2 on a bad command line.

#include "sensor_msgs/msg/Imu.h"

#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace {

int usage() {
  std::fprintf(stderr, "usage: cyclone_publisher --domain N --count C --rate-hz R\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  long domain = -1, count = 0;
  double rate_hz = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    char* end = nullptr;
    if (!std::strcmp(argv[i], "--domain")) domain = std::strtol(argv[i + 1], &end, 10);
    else if (!std::strcmp(argv[i], "--count")) count = std::strtol(argv[i + 1], &end, 10);
    else if (!std::strcmp(argv[i], "--rate-hz")) rate_hz = std::strtod(argv[i + 1], &end);
    else return usage();
    if (*end) return usage();
  }
  if (argc % 2 == 0 || domain < 0 || domain > 232 || count < 1 || count > 100000 || !(rate_hz > 0 && rate_hz <= 1000))
    return usage();
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "cyclone_publisher: no participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  const dds_topic_descriptor_t& d = sensor_msgs_msg_Imu_desc;
  // ROS 2's name on the wire, written out (not derived as alight derives it).
  const dds_topic_descriptor_t ros2{d.m_size, d.m_align, d.m_flagset, d.m_nkeys, "sensor_msgs::msg::dds_::Imu_",
                                    d.m_keys, d.m_nops, d.m_ops, d.m_meta, d.type_information, d.type_mapping,
                                    d.restrict_data_representation};
  const dds_entity_t topic = dds_create_topic(participant, &ros2, "rt/cyclone/imu", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t writer = topic < 0 ? topic : dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) {
    std::fprintf(stderr, "cyclone_publisher: no writer: %s\n", dds_strretcode(-writer));
    dds_delete(participant);
    return 1;
  }
  dds_publication_matched_status_t matched{};
  for (int i = 0; i < 1000 && matched.current_count == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    dds_get_publication_matched_status(writer, &matched);
  }
  if (matched.current_count == 0) std::fprintf(stderr, "cyclone_publisher: no reader matched in 10 s\n");
  long written = 0;
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < count; ++i) {
    std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(i * period));
    sensor_msgs_msg_Imu m{};
    m.header.stamp.sec = static_cast<int32_t>(1000 + i);
    m.header.frame_id = const_cast<char*>("cyclone");
    m.orientation_covariance[0] = -1;
    m.angular_velocity = {static_cast<double>(i), -static_cast<double>(i), 0.5 * static_cast<double>(i)};
    if (dds_write(writer, &m) == DDS_RETCODE_OK) ++written;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last samples out
  std::printf("%ld\n", written);
  dds_delete(participant);
  return written == count ? 0 : 1;
}
