#include <mavlink/signing.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

namespace mavlink {
namespace {

/// SHA-256's constants, as FIPS 180-4 defines them: the first 32 bits of the
/// fractional parts of the square roots (H0) and cube roots (K) of the first
/// primes, computed here in extended precision.
struct Constants {
  std::array<uint32_t, 64> k;
  std::array<uint32_t, 8> h0;
  Constants() {
    int primes[64], n = 0;
    for (int c = 2; n < 64; ++c) {
      bool prime = true;
      for (int d = 2; d * d <= c && prime; ++d) prime = c % d != 0;
      if (prime) primes[n++] = c;
    }
    const auto fraction_bits = [](long double x) {
      return static_cast<uint32_t>((x - std::floor(x)) * 4294967296.0L);
    };
    for (int i = 0; i < 64; ++i) k[i] = fraction_bits(std::cbrt(static_cast<long double>(primes[i])));
    for (int i = 0; i < 8; ++i) h0[i] = fraction_bits(std::sqrt(static_cast<long double>(primes[i])));
  }
};
const Constants& constants() {
  static const Constants c;
  return c;
}

uint32_t rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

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
std::array<uint8_t, 6> signature(const SigningKey& key, std::span<const uint8_t> frame,
                                 std::span<const uint8_t> link_and_time) {
  Sha256 h;
  h.update(key);
  h.update(frame);
  h.update(link_and_time);
  const std::array<uint8_t, 32> digest = h.finish();
  std::array<uint8_t, 6> s;
  std::copy_n(digest.begin(), 6, s.begin());
  return s;
}

}  // namespace

Sha256::Sha256() : h_(constants().h0) {}

void Sha256::block(const uint8_t* p) {
  const auto& k = constants().k;
  uint32_t w[64];
  for (int t = 0; t < 16; ++t)
    w[t] = static_cast<uint32_t>(p[4 * t]) << 24 | static_cast<uint32_t>(p[4 * t + 1]) << 16 |
           static_cast<uint32_t>(p[4 * t + 2]) << 8 | p[4 * t + 3];
  for (int t = 16; t < 64; ++t) {
    const uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
    const uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6], hh = h_[7];
  for (int t = 0; t < 64; ++t) {
    const uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[t] + w[t];
    const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
    hh = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  const uint32_t v[8] = {a, b, c, d, e, f, g, hh};
  for (int i = 0; i < 8; ++i) h_[i] += v[i];
}

void Sha256::update(std::span<const uint8_t> data) {
  length_ += data.size();
  for (const uint8_t byte : data) {
    pending_[used_++] = byte;
    if (used_ == 64) {
      block(pending_.data());
      used_ = 0;
    }
  }
}

std::array<uint8_t, 32> Sha256::finish() {
  const uint64_t bits = length_ * 8;
  const uint8_t one = 0x80, zero = 0;
  update(std::span<const uint8_t>(&one, 1));
  while (used_ != 56) update(std::span<const uint8_t>(&zero, 1));
  uint8_t size[8];
  for (int i = 0; i < 8; ++i) size[i] = static_cast<uint8_t>(bits >> (56 - 8 * i));
  update(size);
  std::array<uint8_t, 32> out;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j) out[4 * i + j] = static_cast<uint8_t>(h_[i] >> (24 - 8 * j));
  return out;
}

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

uint64_t signing_timestamp(int64_t unix_ns) {
  const int64_t since = unix_ns - kEpoch2015 * 1'000'000'000LL;
  return since > 0 ? static_cast<uint64_t>(since / 10'000) : 0;
}

size_t Signer::sign(std::array<uint8_t, kMaxFrame>& frame, size_t length, const Definition& d,
                    int64_t unix_ns) {
  frame[2] |= kSignedFlag;
  const size_t body = length - kChecksum;  // header and payload
  uint16_t crc = crc_accumulate(kCrcInit, std::span<const uint8_t>(frame.data() + 1, body - 1));
  const uint8_t extra = crc_extra(d);
  crc = crc_accumulate(crc, std::span<const uint8_t>(&extra, 1));
  frame[body] = static_cast<uint8_t>(crc & 0xffu);
  frame[body + 1] = static_cast<uint8_t>(crc >> 8);
  last_ = std::max(signing_timestamp(unix_ns), last_ + 1);
  uint8_t* tail = frame.data() + length;
  tail[0] = link_id_;
  put48(tail + 1, last_);
  const std::array<uint8_t, 6> s = signature(key_, std::span<const uint8_t>(frame.data(), length),
                                             std::span<const uint8_t>(tail, 7));
  std::copy(s.begin(), s.end(), tail + 7);
  return length + 13;
}

Verifier::Verdict Verifier::check(const Frame& frame, int64_t unix_ns) {
  if (!frame.signed_frame || frame.wire.size() < kHeader + kChecksum) return Verdict::kBadSignature;
  const uint8_t* tail = frame.signature.data();
  const std::array<uint8_t, 6> s =
      signature(key_, frame.wire, std::span<const uint8_t>(tail, 7));
  if (!std::equal(s.begin(), s.end(), tail + 7)) return Verdict::kBadSignature;
  const uint8_t link = tail[0];
  const uint64_t timestamp = get48(tail + 1);
  const uint64_t local = std::max(latest_, signing_timestamp(unix_ns));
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

}  // namespace mavlink
