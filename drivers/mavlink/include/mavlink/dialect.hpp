#pragma once
/// The MAVLink common dialect as published (common.xml with standard.xml and
/// minimal.xml): every message's id, name, fields, lengths and CRC_EXTRA,
/// generated at build time from the published definitions that the npm
/// package mavlink-mappings carries (drivers/mavlink/tools/dialect_table.js;
/// never written by hand, never committed). The build holds alight's own
/// messages (messages.hpp) to it, and CRC_EXTRA as codec.hpp computes it from
/// the fields to the published value of every message.

#include <mavlink/codec.hpp>

#include <cstdint>
#include <span>
#include <string_view>

namespace mavlink {

/// A message as published: its definition (the fields CRC_EXTRA covers, the
/// payload without and with the extensions) and its CRC_EXTRA.
struct PublishedMessage {
  Definition definition;
  uint8_t crc_extra;
};

/// Every message of the common dialect, by rising id.
std::span<const PublishedMessage> common_dialect();
/// Where the table came from ("mavlink-mappings 1.0.22-20260311").
std::string_view common_dialect_source();
/// The common dialect's message of `id`; null if it has none.
const PublishedMessage* find_published(uint32_t id);
/// A Registry of every message of the common dialect: a Parser with it reads
/// all of them.
Registry common_dialect_registry();

}  // namespace mavlink
