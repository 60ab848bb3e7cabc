#pragma once
/// MAVLink framing, written from the protocol's specification
/// (mavlink.io/en/guide/serialization.html): MAVLink 2 frames out, MAVLink 1
/// and 2 frames in, the X.25 (CRC-16/MCRF4XX) checksum seeded with each
/// message's CRC_EXTRA, MAVLink 2's truncation of trailing zero bytes, and
/// signed frames read (their signature skipped, not checked).
///
/// Messages (messages.hpp) are plain structs with pack()/unpack() over their
/// wire order; each has a Definition from which its CRC_EXTRA is computed as
/// the specification says, so that a field out of place fails the build.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mavlink {

/// CRC-16/MCRF4XX ("X.25" in MAVLink's words) of `bytes`, continuing from `crc`.
constexpr uint16_t crc_accumulate(uint16_t crc, std::span<const uint8_t> bytes) {
  for (const uint8_t b : bytes) {
    uint8_t t = static_cast<uint8_t>(b ^ (crc & 0xffu));
    t = static_cast<uint8_t>(t ^ (t << 4));
    crc = static_cast<uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
  }
  return crc;
}
constexpr uint16_t crc_accumulate(uint16_t crc, std::string_view text) {
  for (const char c : text) {
    const uint8_t b = static_cast<uint8_t>(c);
    crc = crc_accumulate(crc, std::span<const uint8_t>(&b, 1));
  }
  return crc;
}
inline constexpr uint16_t kCrcInit = 0xffff;

/// One field of a message definition as the XML says it: type name
/// ("uint64_t", "float", …), field name, array length (0: not an array).
struct Field {
  std::string_view type, name;
  uint8_t array = 0;
};

/// A message's identity: id, name, its fields in wire order without the
/// extensions (those are all CRC_EXTRA covers), and its payload lengths.
struct Definition {
  uint32_t id;
  std::string_view name;
  std::span<const Field> fields;
  uint8_t base_length;  ///< without the MAVLink 2 extension fields [bytes]
  uint8_t length;       ///< with them [bytes]
};

/// CRC_EXTRA: the checksum of "NAME " and of "type name " (and the array
/// length, a byte) for each field, folded to 8 bits.
constexpr uint8_t crc_extra(std::string_view name, std::span<const Field> fields) {
  uint16_t crc = crc_accumulate(kCrcInit, name);
  crc = crc_accumulate(crc, std::string_view(" "));
  for (const Field& f : fields) {
    crc = crc_accumulate(crc, f.type);
    crc = crc_accumulate(crc, std::string_view(" "));
    crc = crc_accumulate(crc, f.name);
    crc = crc_accumulate(crc, std::string_view(" "));
    if (f.array) crc = crc_accumulate(crc, std::span<const uint8_t>(&f.array, 1));
  }
  return static_cast<uint8_t>((crc & 0xffu) ^ (crc >> 8));
}
constexpr uint8_t crc_extra(const Definition& d) { return crc_extra(d.name, d.fields); }

/// A frame's header fields and its payload (zero-filled to the message's
/// length when it is known, MAVLink 2 truncation undone).
struct Frame {
  uint8_t version = 2;  ///< 1 or 2
  uint8_t seq = 0;
  uint8_t system = 0, component = 0;
  uint32_t id = 0;
  bool signed_frame = false;  ///< carried a signature (checked by a Verifier, signing.hpp)
  std::vector<uint8_t> payload;
  /// Of a signed frame: its bytes as sent (header, payload, checksum) and its
  /// 13 signature bytes (link id, timestamp, signature).
  std::vector<uint8_t> wire;
  std::array<uint8_t, 13> signature{};
};

/// Little-endian field writer and reader over a payload (the byte order of
/// x86-64 and ARM as Linux runs them). Past the end the writer writes
/// nothing and the reader reads zeros: MAVLink's truncated payloads.
class Writer {
 public:
  explicit Writer(std::span<uint8_t> out) : out_(out) {}
  template <typename T>
  Writer& put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    if (at_ + sizeof value <= out_.size()) std::memcpy(out_.data() + at_, &value, sizeof value);
    at_ += sizeof value;
    return *this;
  }
  /// Bytes put (also those beyond the end, not written).
  size_t size() const { return at_; }

 private:
  std::span<uint8_t> out_;
  size_t at_ = 0;
};
class Reader {
 public:
  explicit Reader(std::span<const uint8_t> in) : in_(in) {}
  template <typename T>
  T get() {
    static_assert(std::is_arithmetic_v<T>);
    uint8_t bytes[sizeof(T)] = {};
    if (at_ < in_.size()) std::memcpy(bytes, in_.data() + at_, std::min(sizeof(T), in_.size() - at_));
    at_ += sizeof(T);
    T value;
    std::memcpy(&value, bytes, sizeof value);
    return value;
  }

 private:
  std::span<const uint8_t> in_;
  size_t at_ = 0;
};

/// The largest MAVLink 2 frame: 10 header bytes, 255 payload, 2 checksum, 13 signature.
inline constexpr size_t kMaxFrame = 10 + 255 + 2 + 13;

/// A MAVLink 2 frame of `payload` (the message's full length: trailing zeros
/// are cut here, one byte kept) into `out`; returns its length.
size_t encode(const Definition& message, uint8_t seq, uint8_t system, uint8_t component,
              std::span<const uint8_t> payload, std::array<uint8_t, kMaxFrame>& out);

/// The messages a Parser knows, by id: their definitions and CRC_EXTRA.
class Registry {
 public:
  struct Known {
    Definition definition;
    uint8_t crc_extra;
  };
  void add(const Definition& d);
  const Known* find(uint32_t id) const;

 private:
  std::vector<Known> known_;
};

/// How bytes reach a Parser: a stream (a serial line's bytes, in any pieces: a
/// frame continues from one piece into the next) or datagrams (UDP: each piece
/// fed is whole, and a frame never continues into the next one).
enum class Framing { kStream, kDatagrams };

/// Frames out of UDP datagrams or a serial line's bytes. Bytes before a start
/// marker are skipped. A start marker whose message is not known here (its
/// CRC_EXTRA unknown: it cannot be checked), or whose frame fails its
/// checksum, is skipped alone and the search goes on from the next byte: a
/// false marker never costs a good frame after it, and a frame is never
/// waited for longer than its known message's length. With datagrams a frame
/// that the end of its datagram cuts short is skipped the same way (counted as
/// truncated): it is never completed with the next datagram's bytes.
class Parser {
 public:
  explicit Parser(const Registry& known, Framing framing = Framing::kStream) : known_(&known), framing_(framing) {}
  /// Bytes read: one datagram, or a piece of the stream.
  void feed(std::span<const uint8_t> bytes);
  /// The next complete frame, if any.
  bool next(Frame& frame);

  struct Counts {
    uint64_t frames = 0;         ///< good frames of known messages
    uint64_t crc_errors = 0;     ///< known messages with a wrong checksum (or unknown flags)
    uint64_t unknown = 0;        ///< start markers of messages not known (or of noise)
    uint64_t skipped_bytes = 0;  ///< bytes outside any frame
    uint64_t lost = 0;           ///< frames missed, from gaps in each sender's sequence numbers
    uint64_t truncated = 0;      ///< frames cut short by the end of their datagram
  };
  const Counts& counts() const { return counts_; }

  /// Frames of messages not known here that look whole — their length ends at
  /// their datagram's end or at another start marker — by sender and id (at
  /// most kMostUnknownKinds kinds): unchecked (without the message's CRC_EXTRA
  /// nothing can be), and skipped as unknown start markers all the same.
  struct UnknownFrames {
    uint8_t system = 0, component = 0;
    uint32_t id = 0;
    uint64_t count = 0;
  };
  static constexpr size_t kMostUnknownKinds = 256;
  const std::vector<UnknownFrames>& unknown_frames() const { return unknown_frames_; }

 private:
  const Registry* known_;
  Framing framing_;
  std::vector<uint8_t> buffer_;
  size_t start_ = 0;  // first unparsed byte of buffer_
  std::vector<size_t> ends_;  // datagrams: where each fed and not yet parsed ends in buffer_
  Counts counts_;
  // Last sequence number per sender (system << 8 | component), for the lost count.
  std::vector<std::pair<uint16_t, uint8_t>> last_seq_;
  std::vector<UnknownFrames> unknown_frames_;
  void note_sequence(const Frame& frame);
  void note_unknown(const uint8_t* p, size_t available);
};

}  // namespace mavlink
