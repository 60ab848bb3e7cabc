// The common dialect's table (generated into the build folder) and the build's
// checks of alight's own messages against it.

#include <mavlink/dialect.hpp>
#include <mavlink/messages.hpp>

#include <mavlink/generated/common_dialect.hpp>

#include <algorithm>

namespace mavlink {
namespace {

using generated::kCommonDialect;

constexpr bool rising_ids() {
  for (size_t i = 1; i < std::size(kCommonDialect); ++i)
    if (kCommonDialect[i - 1].definition.id >= kCommonDialect[i].definition.id) return false;
  return true;
}
static_assert(rising_ids(), "the generated table is not sorted by id");

/// CRC_EXTRA as codec.hpp computes it from a message's fields, for every
/// message of the dialect, against the value published with it.
constexpr bool every_crc_extra_as_published() {
  for (const PublishedMessage& m : kCommonDialect)
    if (crc_extra(m.definition) != m.crc_extra) return false;
  return true;
}
static_assert(every_crc_extra_as_published(),
              "crc_extra() disagrees with a published CRC_EXTRA of the common dialect");

// By index, not by pointer: a pointer compared in a constant expression is
// not one under UBSan's null checks (the debug build's).
constexpr size_t kNone = std::size(kCommonDialect);
constexpr size_t published(uint32_t id) {
  for (size_t i = 0; i < std::size(kCommonDialect); ++i)
    if (kCommonDialect[i].definition.id == id) return i;
  return kNone;
}

/// One of alight's messages as its definition says it, against the published one: the
/// same id, name, fields (type, name, array length, in wire order), lengths and CRC_EXTRA.
constexpr bool as_published(const Definition& ours) {
  const size_t i = published(ours.id);
  if (i == kNone) return false;
  const Definition& theirs = kCommonDialect[i].definition;
  if (ours.name != theirs.name || ours.base_length != theirs.base_length ||
      ours.length != theirs.length || ours.fields.size() != theirs.fields.size() ||
      crc_extra(ours) != kCommonDialect[i].crc_extra)
    return false;
  for (size_t i = 0; i < ours.fields.size(); ++i)
    if (ours.fields[i].type != theirs.fields[i].type || ours.fields[i].name != theirs.fields[i].name ||
        ours.fields[i].array != theirs.fields[i].array)
      return false;
  return true;
}
static_assert(as_published(Heartbeat::kDefinition));
static_assert(as_published(Attitude::kDefinition));
static_assert(as_published(LocalPositionNed::kDefinition));
static_assert(as_published(HighresImu::kDefinition));
static_assert(as_published(Timesync::kDefinition));
static_assert(as_published(SetAttitudeTarget::kDefinition));
static_assert(as_published(LandingTarget::kDefinition));
static_assert(as_published(GimbalDeviceSetAttitude::kDefinition));
static_assert(as_published(GimbalDeviceAttitudeStatus::kDefinition));

}  // namespace

std::span<const PublishedMessage> common_dialect() { return kCommonDialect; }

std::string_view common_dialect_source() { return generated::kSource; }

const PublishedMessage* find_published(uint32_t id) {
  const auto at = std::lower_bound(std::begin(kCommonDialect), std::end(kCommonDialect), id,
                                   [](const PublishedMessage& m, uint32_t v) { return m.definition.id < v; });
  return at != std::end(kCommonDialect) && at->definition.id == id ? &*at : nullptr;
}

Registry common_dialect_registry() {
  Registry r;
  for (const PublishedMessage& m : kCommonDialect) r.add(m.definition);
  return r;
}

}  // namespace mavlink
