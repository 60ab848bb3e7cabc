#include <mavlink/signing.hpp>

#include <openssl/crypto.h>
#include <openssl/evp.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>

namespace mavlink {

// One EVP context a hasher, made once: signing a frame allocates nothing.
struct Sha256::Context {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  Context() {
    // Without a context or SHA-256 nothing can be signed or checked: a broken
    // installation, not a run-time condition.
    if (!ctx || EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) != 1) std::abort();
  }
  ~Context() { EVP_MD_CTX_free(ctx); }
};

Sha256::Sha256() : context_(std::make_unique<Context>()) {}
Sha256::~Sha256() = default;
Sha256::Sha256(Sha256&&) noexcept = default;
Sha256& Sha256::operator=(Sha256&&) noexcept = default;

void Sha256::update(std::span<const uint8_t> data) {
  if (!data.empty()) EVP_DigestUpdate(context_->ctx, data.data(), data.size());
}

std::array<uint8_t, 32> Sha256::finish() {
  std::array<uint8_t, 32> out{};
  unsigned length = 0;
  EVP_DigestFinal_ex(context_->ctx, out.data(), &length);
  EVP_DigestInit_ex(context_->ctx, EVP_sha256(), nullptr);
  return out;
}

namespace {

constexpr size_t kHeader = 10, kChecksum = 2;
constexpr uint8_t kSignedFlag = 0x01;
// 2015-01-01T00:00:00Z in Unix seconds: the signatures' epoch.
constexpr int64_t kEpoch2015 = 1420070400;

void put48(uint8_t* out, uint64_t v) {
  for (int i = 0; i < 6; ++i) out[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint64_t get48(const uint8_t* in) {
  uint64_t v = 0;
  for (int i = 0; i < 6; ++i) v |= static_cast<uint64_t>(in[i]) << (8 * i);
  return v;
}

/// The 6 signature bytes of `frame` (header, payload, checksum) with link id and timestamp.
std::array<uint8_t, 6> signature(Sha256& sha, const SigningKey& key, std::span<const uint8_t> frame,
                                 std::span<const uint8_t> link_and_time) {
  sha.update(key);
  sha.update(frame);
  sha.update(link_and_time);
  const std::array<uint8_t, 32> digest = sha.finish();
  std::array<uint8_t, 6> s;
  std::copy_n(digest.begin(), 6, s.begin());
  return s;
}

}  // namespace

std::optional<SigningKey> parse_signing_key(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  if (text.size() != 64) return std::nullopt;
  const auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
  };
  SigningKey key;
  for (size_t i = 0; i < 32; ++i) {
    const int hi = digit(text[2 * i]), lo = digit(text[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    key[i] = static_cast<uint8_t>(hi << 4 | lo);
  }
  return key;
}

SigningKey key_from_passphrase(std::string_view passphrase) {
  Sha256 sha;
  sha.update(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(passphrase.data()),
                                      passphrase.size()));
  return sha.finish();
}

std::optional<std::string> passphrase_of_file_text(std::string_view text) {
  if (text.ends_with("\r\n"))
    text.remove_suffix(2);
  else if (text.ends_with('\n'))
    text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  return std::string(text);
}

uint64_t signing_timestamp(int64_t unix_ns) {
  const int64_t since = unix_ns - kEpoch2015 * 1'000'000'000LL;
  return since > 0 ? static_cast<uint64_t>(since / 10'000) : 0;
}

uint64_t timestamp_of(const Frame& frame) { return get48(frame.signature.data() + 1); }

Signer::Signer(const SigningKey& key, uint8_t link_id, uint64_t floor)
    : key_(key), link_id_(link_id), last_(std::min(floor, kMaxSigningTimestamp)) {}

void Signer::take_up(uint64_t timestamp) { last_ = std::max(last_, std::min(timestamp, kMaxSigningTimestamp)); }

size_t Signer::sign(std::array<uint8_t, kMaxFrame>& frame, size_t length, const Definition& d,
                    int64_t unix_ns) {
  frame[2] |= kSignedFlag;
  const size_t body = length - kChecksum;  // header and payload
  uint16_t crc = crc_accumulate(kCrcInit, std::span<const uint8_t>(frame.data() + 1, body - 1));
  const uint8_t extra = crc_extra(d);
  crc = crc_accumulate(crc, std::span<const uint8_t>(&extra, 1));
  frame[body] = static_cast<uint8_t>(crc & 0xffu);
  frame[body + 1] = static_cast<uint8_t>(crc >> 8);
  last_ = std::min(std::max(signing_timestamp(unix_ns), last_ + 1), kMaxSigningTimestamp);
  uint8_t* tail = frame.data() + length;
  tail[0] = link_id_;
  put48(tail + 1, last_);
  const std::array<uint8_t, 6> s = signature(sha_, key_, std::span<const uint8_t>(frame.data(), length),
                                             std::span<const uint8_t>(tail, 7));
  std::copy(s.begin(), s.end(), tail + 7);
  return length + 13;
}

Verifier::Verdict Verifier::check(const Frame& frame, int64_t unix_ns, uint64_t own_timestamp) {
  if (!frame.signed_frame || frame.wire.size() < kHeader + kChecksum) return Verdict::kBadSignature;
  const uint8_t* tail = frame.signature.data();
  const std::array<uint8_t, 6> s = signature(sha_, key_, frame.wire, std::span<const uint8_t>(tail, 7));
  // In constant time: how many leading bytes of a forgery are right must not show in the time taken.
  if (CRYPTO_memcmp(s.data(), tail + 7, s.size()) != 0) return Verdict::kBadSignature;
  const uint8_t link = tail[0];
  const uint64_t timestamp = get48(tail + 1);
  const uint64_t local = std::max({latest_, signing_timestamp(unix_ns), own_timestamp});
  constexpr uint64_t kMinute = 60ull * 100'000;  // [10 µs]
  auto stream = std::find_if(streams_.begin(), streams_.end(), [&](const Stream& st) {
    return st.system == frame.system && st.component == frame.component && st.link == link;
  });
  if (stream != streams_.end() ? timestamp <= stream->last : timestamp + kMinute < local)
    return Verdict::kReplayed;
  if (stream == streams_.end())
    streams_.push_back({frame.system, frame.component, link, timestamp});
  else
    stream->last = timestamp;
  latest_ = std::max(latest_, timestamp);
  return Verdict::kGood;
}

std::optional<uint64_t> load_signing_timestamp(const std::string& path, std::string& reason) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    reason = std::strerror(errno);
    return std::nullopt;
  }
  struct stat st{};
  char text[64] = {};
  ssize_t n = -1;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    reason = "not a regular file";
  else if ((n = ::read(fd, text, sizeof text)) < 0)
    reason = std::strerror(errno);
  ::close(fd);
  if (n < 0) return std::nullopt;
  std::string_view digits(text, static_cast<size_t>(n));
  if (digits.ends_with('\n')) digits.remove_suffix(1);
  uint64_t value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() ||
      value > kMaxSigningTimestamp) {
    reason = "not a signing timestamp (a decimal number of 10 µs since 2015, 48 bits)";
    return std::nullopt;
  }
  return value;
}

bool save_signing_timestamp(const std::string& path, uint64_t timestamp, std::string& reason) {
  std::string temporary = path + ".XXXXXX";
  const int fd = ::mkostemp(temporary.data(), O_CLOEXEC);
  if (fd < 0) {
    reason = std::string("cannot create a file beside it: ") + std::strerror(errno);
    return false;
  }
  const std::string text = std::to_string(timestamp) + "\n";
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                       ::fsync(fd) == 0;
  const int error = errno;
  ::close(fd);
  if (!written || ::rename(temporary.c_str(), path.c_str()) != 0) {
    reason = std::strerror(written ? errno : error);
    ::unlink(temporary.c_str());
    return false;
  }
  return true;
}

}  // namespace mavlink
