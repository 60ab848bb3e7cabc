// MAVLink 2 message signing (drivers/mavlink signing.cpp): the Verifier's
// checks of signature, link, timestamps and replays, and the key parser.
//
// Input: frames as a link reads them (parsed as one stream). Each frame is
// checked as it came (a signature of random bytes: bad), then, so that the
// checks past the signature are reached too, signed again with the key at a
// time taken from its payload's first bytes and checked once more. The input
// as text is also read as a signing key.
// Checked beyond "no crash": a frame signed with the key is never a bad signature.

#include <mavlink/messages.hpp>
#include <mavlink/signing.hpp>

#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const mavlink::Registry known = mavlink::common_messages();
  constexpr mavlink::SigningKey kKey = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                        17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32};
  constexpr int64_t kNow = 1'800'000'000'000'000'000;  // [ns since 1970]: 2027

  (void)mavlink::parse_signing_key(std::string_view(reinterpret_cast<const char*>(data), size));

  mavlink::Parser parser(known);
  parser.feed(std::span<const uint8_t>(data, size));
  mavlink::Verifier verifier(kKey);
  mavlink::Frame frame;
  while (parser.next(frame)) {
    (void)verifier.check(frame, kNow);
    const mavlink::Registry::Known* k = known.find(frame.id);
    int64_t offset_ns = 0;  // from the signer's clock to the verifier's
    std::memcpy(&offset_ns, frame.payload.data(), std::min(sizeof offset_ns, frame.payload.size()));
    mavlink::Signer signer(kKey, frame.seq);
    std::array<uint8_t, mavlink::kMaxFrame> wire;
    size_t n = mavlink::encode(k->definition, frame.seq, frame.system, frame.component, frame.payload, wire);
    n = signer.sign(wire, n, k->definition, kNow + offset_ns % (int64_t{3600} * 1'000'000'000));
    mavlink::Parser one(known, mavlink::Framing::kDatagrams);
    one.feed(std::span<const uint8_t>(wire.data(), n));
    mavlink::Frame signed_frame;
    if (!one.next(signed_frame) || !signed_frame.signed_frame) std::abort();
    if (verifier.check(signed_frame, kNow) == mavlink::Verifier::Verdict::kBadSignature) std::abort();
  }
  return 0;
}
