// MAVLink 2 signing: the SHA-256 wrapper (OpenSSL's) against FIPS 180-4's
// examples, keys from hex and from passphrases, signed frames checked,
// tampered with and played again, timestamps taken up from the other end and
// kept in a file across restarts.

#include <mavlink/codec.hpp>
#include <mavlink/messages.hpp>
#include <mavlink/signing.hpp>

#include "temporary_folder.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace mavlink {
namespace {

std::string hex(std::span<const uint8_t> bytes) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (const uint8_t b : bytes) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

std::string sha256_hex(const std::string& text) {
  Sha256 h;
  h.update(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
  return hex(h.finish());
}

TEST(Sha256, TheStandardsExamples) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Fed in pieces across the block boundaries: the same digest.
  Sha256 h;
  const std::string text(1000, 'a');
  for (size_t at = 0; at < text.size(); at += 37)
    h.update(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()) + at,
                                      std::min<size_t>(37, text.size() - at)));
  EXPECT_EQ(hex(h.finish()), sha256_hex(text));
}

TEST(Signing, KeysFromHex) {
  const auto key = parse_signing_key(
      "  00112233445566778899aabbccddeeff00112233445566778899AABBCCDDEEFF\n");
  ASSERT_TRUE(key);
  EXPECT_EQ((*key)[0], 0x00);
  EXPECT_EQ((*key)[10], 0xaa);
  EXPECT_EQ((*key)[31], 0xff);
  EXPECT_FALSE(parse_signing_key("0011"));
  EXPECT_FALSE(parse_signing_key(std::string(63, '0') + "g"));
  EXPECT_FALSE(parse_signing_key(std::string(66, '0')));
}

TEST(Signing, KeysFromPassphrasesAsGroundStationsMakeThem) {
  // SHA-256 of the passphrase's bytes (MAVProxy's passphrase_to_key, QGroundControl's
  // QCryptographicHash::Sha256 of the key text).
  EXPECT_EQ(hex(key_from_passphrase("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex(key_from_passphrase("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // A file's passphrase: one line end dropped, nothing else.
  EXPECT_EQ(passphrase_of_file_text("abc\n"), "abc");
  EXPECT_EQ(passphrase_of_file_text("abc\r\n"), "abc");
  EXPECT_EQ(passphrase_of_file_text(" abc \n\n"), " abc \n");
  EXPECT_FALSE(passphrase_of_file_text("\n"));
  EXPECT_FALSE(passphrase_of_file_text(""));
}

struct SignedStream {
  SigningKey key = *parse_signing_key(std::string(64, '7'));
  Signer signer{key, 3};
  const Registry known = common_messages();
  int64_t unix_ns = 1'800'000'000'000'000'000;  // 2027
  uint8_t seq = 0;

  std::vector<uint8_t> frame(float x) {
    LandingTarget t;
    t.x = x;
    t.position_valid = 1;
    std::array<uint8_t, kMaxFrame> bytes;
    const size_t n = encode(t, seq++, 1, 191, bytes);
    const size_t signed_n = signer.sign(bytes, n, LandingTarget::kDefinition, unix_ns);
    unix_ns += 1'000'000;
    return {bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(signed_n)};
  }
  std::vector<Frame> parse(const std::vector<uint8_t>& bytes) {
    Parser parser(known);
    parser.feed(bytes);
    std::vector<Frame> frames;
    Frame f;
    while (parser.next(f)) frames.push_back(f);
    return frames;
  }
};

TEST(Signing, SignedFramesCheckedTamperedAndPlayedAgain) {
  SignedStream s;
  Verifier verifier(s.key);
  const std::vector<uint8_t> first = s.frame(1.5f), second = s.frame(2.5f);
  EXPECT_EQ(first.size(), 12u + 60u + 13u);
  EXPECT_EQ(first[2] & 1, 1);  // the signed flag
  EXPECT_EQ(first[12 + 60], 3);  // link id
  std::vector<Frame> frames = s.parse(first);
  ASSERT_EQ(frames.size(), 1u);  // the checksum redone over the flag
  ASSERT_TRUE(frames[0].signed_frame);
  EXPECT_EQ(LandingTarget::unpack(frames[0].payload).x, 1.5f);
  EXPECT_EQ(verifier.check(frames[0], s.unix_ns), Verifier::Verdict::kGood);
  // The same frame again: a replay.
  EXPECT_EQ(verifier.check(frames[0], s.unix_ns), Verifier::Verdict::kReplayed);
  const std::vector<Frame> next = s.parse(second);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(verifier.check(next[0], s.unix_ns), Verifier::Verdict::kGood);

  // A payload byte changed (past the checksum, as a forger would who redoes
  // it): the signature fails.
  Frame forged = s.parse(s.frame(3.5f))[0];
  forged.wire[12] ^= 0x10;
  EXPECT_EQ(verifier.check(forged, s.unix_ns), Verifier::Verdict::kBadSignature);
  // Another key.
  Frame good = s.parse(s.frame(4.5f))[0];
  Verifier stranger(*parse_signing_key(std::string(64, '8')));
  EXPECT_EQ(stranger.check(good, s.unix_ns), Verifier::Verdict::kBadSignature);
  EXPECT_EQ(verifier.check(good, s.unix_ns), Verifier::Verdict::kGood);

  // A new stream (another link) more than a minute behind what was seen: refused.
  SignedStream old;
  old.signer = Signer(old.key, 9);
  old.unix_ns = s.unix_ns - 120'000'000'000LL;
  EXPECT_EQ(verifier.check(old.parse(old.frame(5.5f))[0], s.unix_ns), Verifier::Verdict::kReplayed);
  // An unsigned frame is no signed one.
  std::array<uint8_t, kMaxFrame> bytes;
  const size_t n = encode(LandingTarget{}, 0, 1, 191, bytes);
  const std::vector<Frame> plain = s.parse({bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(n)});
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_EQ(verifier.check(plain[0], s.unix_ns), Verifier::Verdict::kBadSignature);
}

TEST(Signing, EveryByteOfTheMacCounts) {
  SignedStream s;
  Verifier verifier(s.key);
  const Frame good = s.parse(s.frame(1.0f))[0];
  for (size_t i = 7; i < 13; ++i)
    for (const uint8_t flip : {0x01, 0x80}) {
      Frame tampered = good;
      tampered.signature[i] ^= flip;
      EXPECT_EQ(verifier.check(tampered, s.unix_ns), Verifier::Verdict::kBadSignature) << i;
    }
  // The timestamp and the link id are signed too.
  for (const size_t i : {0u, 1u, 6u}) {
    Frame tampered = good;
    tampered.signature[i] ^= 0x01;
    EXPECT_EQ(verifier.check(tampered, s.unix_ns), Verifier::Verdict::kBadSignature) << i;
  }
  EXPECT_EQ(verifier.check(good, s.unix_ns), Verifier::Verdict::kGood);
}

TEST(Signing, OurTimestampTakesUpTheOtherEndsNewest) {
  // Our clock a day behind the autopilot's: once a frame of its is accepted,
  // ours sign above its timestamp, not at our clock's.
  SignedStream autopilot;
  const int64_t ours_ns = autopilot.unix_ns - 86'400'000'000'000LL;
  Verifier verifier(autopilot.key);
  const Frame theirs = autopilot.parse(autopilot.frame(1.0f))[0];
  ASSERT_EQ(verifier.check(theirs, ours_ns), Verifier::Verdict::kGood);
  Signer signer(autopilot.key, 0);
  signer.take_up(timestamp_of(theirs));
  EXPECT_EQ(verifier.latest(), timestamp_of(theirs));
  std::array<uint8_t, kMaxFrame> bytes;
  const size_t n = signer.sign(bytes, encode(Heartbeat{}, 0, 1, 191, bytes), Heartbeat::kDefinition, ours_ns);
  SignedStream reader;
  const std::vector<Frame> frames = reader.parse({bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(n)});
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(timestamp_of(frames[0]), timestamp_of(theirs) + 1);
  // Taking up an older one changes nothing.
  signer.take_up(1);
  EXPECT_EQ(signer.last(), timestamp_of(theirs) + 1);
  // A recording of another stream two minutes old, played to us: refused by
  // our own timestamp, though our clock is a day behind it.
  SignedStream recorded;
  recorded.signer = Signer(recorded.key, 5);
  recorded.unix_ns = autopilot.unix_ns - 120'000'000'000LL;
  const Frame old = recorded.parse(recorded.frame(2.0f))[0];
  Verifier fresh(autopilot.key);
  EXPECT_EQ(fresh.check(old, ours_ns, signer.last()), Verifier::Verdict::kReplayed);
  EXPECT_EQ(Verifier(autopilot.key).check(old, ours_ns), Verifier::Verdict::kGood);  // by the clock alone
}

TEST(Signing, AFloorKeptAcrossARestart) {
  // A computer that boots with its clock in 2020, after signing in 2027: its
  // frames carry timestamps above the kept one, not 2020's.
  SignedStream s;
  const uint64_t kept = signing_timestamp(s.unix_ns);
  Signer restarted(s.key, 0, kept);
  std::array<uint8_t, kMaxFrame> bytes;
  const int64_t year_2020_ns = 1'590'000'000'000'000'000;
  const size_t n = restarted.sign(bytes, encode(Heartbeat{}, 0, 1, 191, bytes), Heartbeat::kDefinition,
                                  year_2020_ns);
  const std::vector<Frame> frames = s.parse({bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(n)});
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(timestamp_of(frames[0]), kept + 1);
}

TEST(SigningTimestampFile, SavedWholeAndReadBack) {
  TemporaryFolder folder;
  const std::string file = folder.path + "/link.key.timestamp";
  std::string reason;
  ASSERT_TRUE(save_signing_timestamp(file, 123456789012345ull, reason)) << reason;
  EXPECT_EQ(load_signing_timestamp(file, reason), 123456789012345ull) << reason;
  ASSERT_TRUE(save_signing_timestamp(file, kMaxSigningTimestamp, reason)) << reason;
  EXPECT_EQ(load_signing_timestamp(file, reason), kMaxSigningTimestamp);
  // Readable by its owner only, and no temporary file left beside it.
  struct stat st{};
  ASSERT_EQ(stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(std::system(("test $(ls " + folder.path + " | wc -l) -eq 1").c_str()), 0);
}

TEST(SigningTimestampFile, MissingOrCorruptIsSaid) {
  TemporaryFolder folder;
  std::string reason;
  EXPECT_FALSE(load_signing_timestamp(folder.path + "/none", reason));
  EXPECT_EQ(reason, "No such file or directory");
  EXPECT_FALSE(load_signing_timestamp("/dev/zero", reason));  // never read for ever
  EXPECT_EQ(reason, "not a regular file");
  EXPECT_FALSE(load_signing_timestamp(folder.path, reason));
  const auto corrupt = [&](const std::string& text) {
    const std::string file = folder.write("t", text);
    reason.clear();
    const bool loaded = load_signing_timestamp(file, reason).has_value();
    EXPECT_NE(reason.find("not a signing timestamp"), std::string::npos) << text;
    return loaded;
  };
  EXPECT_FALSE(corrupt(""));
  EXPECT_FALSE(corrupt("12x\n"));
  EXPECT_FALSE(corrupt("-5\n"));
  EXPECT_FALSE(corrupt("281474976710656\n"));  // 2^48
  EXPECT_FALSE(corrupt(std::string(100, '1')));
  // A folder it cannot write to: said, not thrown.
  EXPECT_FALSE(save_signing_timestamp("/proc/alight-none/t", 1, reason));
  EXPECT_NE(reason.find("cannot create a file beside it"), std::string::npos) << reason;
}

TEST(Signing, TimestampsRiseEvenWhenTheClockDoesNot) {
  SignedStream s;
  const int64_t frozen = s.unix_ns;
  Verifier verifier(s.key);
  for (int i = 0; i < 5; ++i) {
    s.unix_ns = frozen;  // a clock that stands still
    EXPECT_EQ(verifier.check(s.parse(s.frame(1.0f))[0], frozen), Verifier::Verdict::kGood) << i;
  }
  EXPECT_EQ(signing_timestamp(1420070400LL * 1'000'000'000 + 10'000), 1u);  // 10 µs after 2015
}

}  // namespace
}  // namespace mavlink
