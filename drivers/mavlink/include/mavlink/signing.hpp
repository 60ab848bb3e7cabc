#pragma once
/// MAVLink 2 message signing (mavlink.io/en/guide/message_signing.html): a
/// frame's 13-byte signature — link id, a 48-bit timestamp (10 µs since
/// 2015-01-01) and the first 48 bits of SHA-256(secret key, frame, link id,
/// timestamp) — added to frames sent, checked on frames received, with each
/// stream's timestamps rising so that a recorded frame cannot be played again.
///
/// The specification's timestamp rules ("Timestamp handling"), and where
/// each is kept:
/// - each frame sent carries a timestamp above the last one sent (Signer);
/// - our timestamp is never behind the newest accepted from the other end
///   (Signer::take_up, after Verifier::check said kGood);
/// - it is kept in persistent storage and, at start, is the later of the
///   clock's and the stored one (save_signing_timestamp,
///   load_signing_timestamp: the stage mavlink.link keeps it in a file next
///   to the key), so that a computer that boots with an old clock does not
///   sign behind what the autopilot has seen from it and is not refused as
///   a replayer;
/// - a frame read must carry a timestamp above the last of its stream
///   (system, component, link), and a new stream's within a minute of ours
///   (Verifier).
///
/// SHA-256 is OpenSSL's (libcrypto, EVP); the signature is compared in
/// constant time (CRYPTO_memcmp).

#include <mavlink/codec.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mavlink {

/// SHA-256 (FIPS 180-4), by OpenSSL's libcrypto: fed in any pieces, finish()
/// gives the digest and starts a new one.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  void update(std::span<const uint8_t> data);
  std::array<uint8_t, 32> finish();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

using SigningKey = std::array<uint8_t, 32>;
/// 64 hexadecimal digits (whitespace around them allowed) as a key; nullopt if not.
std::optional<SigningKey> parse_signing_key(std::string_view text);
/// The key a ground station makes of a passphrase: SHA-256 of its bytes, as
/// MAVProxy (`signing setup PASSPHRASE`), QGroundControl and Mission Planner
/// derive it (docs/mavlink.md, "Signing").
SigningKey key_from_passphrase(std::string_view passphrase);
/// A passphrase file's text as the passphrase: without one trailing line end
/// ("\n" or "\r\n"); nullopt if nothing is left.
std::optional<std::string> passphrase_of_file_text(std::string_view text);

/// The timestamp of a signature for a time on CLOCK_REALTIME [ns since 1970].
uint64_t signing_timestamp(int64_t unix_ns);
/// A signed frame's timestamp [10 µs since 2015-01-01].
uint64_t timestamp_of(const Frame& frame);
/// The largest timestamp 48 bits hold.
inline constexpr uint64_t kMaxSigningTimestamp = (uint64_t{1} << 48) - 1;

class Signer {
 public:
  /// `floor`: no frame is signed at or below it (a timestamp kept across a restart).
  Signer(const SigningKey& key, uint8_t link_id, uint64_t floor = 0);
  /// Signs the frame `frame[0, length)` that encode() made (of message `d`):
  /// the signed flag set, the checksum redone (it covers the flags), the
  /// signature appended. Returns the new length. The timestamp is the later of
  /// `unix_ns`'s and one more than the last one signed or taken up.
  size_t sign(std::array<uint8_t, kMaxFrame>& frame, size_t length, const Definition& d,
              int64_t unix_ns);
  /// A timestamp accepted from the other end: ours is never behind it.
  void take_up(uint64_t timestamp);
  /// The last timestamp signed or taken up (0: none yet).
  uint64_t last() const { return last_; }

 private:
  SigningKey key_;
  uint8_t link_id_;
  uint64_t last_ = 0;
  Sha256 sha_;
};

class Verifier {
 public:
  explicit Verifier(const SigningKey& key) : key_(key) {}
  enum class Verdict { kGood, kBadSignature, kReplayed };
  /// Whether a signed frame's signature is right and its timestamp later than
  /// the last of its stream (system, component, link) and, for a new stream,
  /// within a minute of the latest seen on any, of `unix_ns`'s and of
  /// `own_timestamp` (ours, Signer::last(): the clock may be behind it).
  Verdict check(const Frame& frame, int64_t unix_ns, uint64_t own_timestamp = 0);
  /// The latest timestamp accepted (0: none yet).
  uint64_t latest() const { return latest_; }

 private:
  SigningKey key_;
  Sha256 sha_;
  struct Stream {
    uint8_t system, component, link;
    uint64_t last;
  };
  std::vector<Stream> streams_;
  uint64_t latest_ = 0;
};

/// Our signing timestamp kept across restarts: a file holding it in decimal
/// (10 µs since 2015-01-01) and a line end.
/// The timestamp in `path`; nullopt with `reason` when it is missing, not a
/// regular file, or does not hold one (no more than 48 bits).
std::optional<uint64_t> load_signing_timestamp(const std::string& path, std::string& reason);
/// Writes `timestamp` to `path` atomically: a temporary file beside it,
/// flushed to the disk, renamed over it (a crash leaves the old file or the
/// new one, never half of one); readable by the owner only. False with
/// `reason` on failure.
bool save_signing_timestamp(const std::string& path, uint64_t timestamp, std::string& reason);

}  // namespace mavlink
