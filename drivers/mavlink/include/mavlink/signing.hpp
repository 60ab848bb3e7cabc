#pragma once
/// MAVLink 2 message signing (mavlink.io/en/guide/message_signing.html): a
/// frame's 13-byte signature — link id, a 48-bit timestamp (10 µs since
/// 2015-01-01) and the first 48 bits of SHA-256(secret key, frame, link id,
/// timestamp) — added to frames sent, checked on frames received, with each
/// stream's timestamps rising so that a recorded frame cannot be played again.

#include <mavlink/codec.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mavlink {

/// SHA-256 (FIPS 180-4), our own.
class Sha256 {
 public:
  Sha256();
  void update(std::span<const uint8_t> data);
  std::array<uint8_t, 32> finish();

 private:
  void block(const uint8_t* p);
  std::array<uint32_t, 8> h_;
  std::array<uint8_t, 64> pending_{};
  size_t used_ = 0;
  uint64_t length_ = 0;  // [bytes]
};

using SigningKey = std::array<uint8_t, 32>;
/// 64 hexadecimal digits (whitespace around them allowed) as a key; nullopt if not.
std::optional<SigningKey> parse_signing_key(std::string_view text);

/// The timestamp of a signature for a time on CLOCK_REALTIME [ns since 1970].
uint64_t signing_timestamp(int64_t unix_ns);

class Signer {
 public:
  Signer(const SigningKey& key, uint8_t link_id) : key_(key), link_id_(link_id) {}
  /// Signs the frame `frame[0, length)` that encode() made (of message `d`):
  /// the signed flag set, the checksum redone (it covers the flags), the
  /// signature appended. Returns the new length. The timestamp is the later of
  /// `unix_ns`'s and one more than the last one signed.
  size_t sign(std::array<uint8_t, kMaxFrame>& frame, size_t length, const Definition& d,
              int64_t unix_ns);

 private:
  SigningKey key_;
  uint8_t link_id_;
  uint64_t last_ = 0;
};

class Verifier {
 public:
  explicit Verifier(const SigningKey& key) : key_(key) {}
  enum class Verdict { kGood, kBadSignature, kReplayed };
  /// Whether a signed frame's signature is right and its timestamp later than
  /// the last of its stream (system, component, link) and within a minute of
  /// the latest seen on any (and of `unix_ns`'s).
  Verdict check(const Frame& frame, int64_t unix_ns);

 private:
  SigningKey key_;
  struct Stream {
    uint8_t system, component, link;
    uint64_t last;
  };
  std::vector<Stream> streams_;
  uint64_t latest_ = 0;
};

}  // namespace mavlink
