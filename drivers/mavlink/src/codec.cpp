#include <mavlink/codec.hpp>

#include <algorithm>

namespace mavlink {
namespace {

constexpr uint8_t kMagic2 = 0xfd, kMagic1 = 0xfe;
constexpr uint8_t kSigned = 0x01;  // incompat_flags: a signature follows the checksum
constexpr size_t kHeader2 = 10, kHeader1 = 6, kChecksum = 2, kSignature = 13;

}  // namespace

size_t encode(const Definition& message, uint8_t seq, uint8_t system, uint8_t component,
              std::span<const uint8_t> payload, std::array<uint8_t, kMaxFrame>& out) {
  // MAVLink 2 sends no trailing zero bytes of the payload (but at least one).
  size_t n = std::min<size_t>(payload.size(), 255);
  while (n > 1 && payload[n - 1] == 0) --n;
  out[0] = kMagic2;
  out[1] = static_cast<uint8_t>(n);
  out[2] = 0;  // incompat_flags
  out[3] = 0;  // compat_flags
  out[4] = seq;
  out[5] = system;
  out[6] = component;
  out[7] = static_cast<uint8_t>(message.id & 0xffu);
  out[8] = static_cast<uint8_t>((message.id >> 8) & 0xffu);
  out[9] = static_cast<uint8_t>((message.id >> 16) & 0xffu);
  std::copy_n(payload.begin(), n, out.begin() + kHeader2);
  uint16_t crc = crc_accumulate(kCrcInit, std::span<const uint8_t>(out.data() + 1, kHeader2 - 1 + n));
  const uint8_t extra = crc_extra(message);
  crc = crc_accumulate(crc, std::span<const uint8_t>(&extra, 1));
  out[kHeader2 + n] = static_cast<uint8_t>(crc & 0xffu);
  out[kHeader2 + n + 1] = static_cast<uint8_t>(crc >> 8);
  return kHeader2 + n + kChecksum;
}

void Registry::add(const Definition& d) {
  // Kept by rising id: a frame's message found by bisection (the whole dialect is 223).
  const auto at = std::lower_bound(known_.begin(), known_.end(), d.id,
                                   [](const Known& k, uint32_t id) { return k.definition.id < id; });
  if (at != known_.end() && at->definition.id == d.id)
    *at = {d, crc_extra(d)};
  else
    known_.insert(at, {d, crc_extra(d)});
}

const Registry::Known* Registry::find(uint32_t id) const {
  const auto at = std::lower_bound(known_.begin(), known_.end(), id,
                                   [](const Known& k, uint32_t v) { return k.definition.id < v; });
  return at != known_.end() && at->definition.id == id ? &*at : nullptr;
}

void Parser::feed(std::span<const uint8_t> bytes) {
  // Drop what is parsed before growing the buffer.
  if (start_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<ptrdiff_t>(start_));
    for (size_t& end : ends_) end -= start_;
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  if (framing_ == Framing::kDatagrams) ends_.push_back(buffer_.size());
}

bool Parser::next(Frame& frame) {
  while (start_ < buffer_.size()) {
    const bool datagrams = framing_ == Framing::kDatagrams;
    if (datagrams && start_ >= ends_.front()) {
      ends_.erase(ends_.begin());
      continue;
    }
    const uint8_t* p = buffer_.data() + start_;
    const size_t available = (datagrams ? ends_.front() : buffer_.size()) - start_;
    // What the bytes at hand cannot finish: a stream waits for the rest; in a
    // datagram there is no rest, and the marker is skipped.
    const auto incomplete = [&] {
      if (!datagrams) return true;
      ++counts_.truncated;
      ++start_;
      ++counts_.skipped_bytes;
      return false;
    };
    if (p[0] != kMagic2 && p[0] != kMagic1) {
      ++start_;
      ++counts_.skipped_bytes;
      continue;
    }
    const bool v2 = p[0] == kMagic2;
    const size_t header = v2 ? kHeader2 : kHeader1;
    if (available < header) {
      if (incomplete()) return false;
      continue;
    }
    const size_t n = p[1];
    const uint32_t id = v2 ? (p[7] | (p[8] << 8) | (p[9] << 16)) : p[5];
    const Registry::Known* known = known_->find(id);
    const Definition* d = known ? &known->definition : nullptr;
    // A message not known (it cannot be checked), or longer than the known
    // one: not a frame to read. Only the start marker is skipped, so that a
    // false one (noise, a byte inside another frame) costs no frame after it.
    if (!d || n > d->length) {
      if (!d) {
        ++counts_.unknown;
        note_unknown(p, available);
      }
      ++start_;
      ++counts_.skipped_bytes;
      continue;
    }
    const bool is_signed = v2 && (p[2] & kSigned);
    const size_t total = header + n + kChecksum + (is_signed ? kSignature : 0);
    if (available < total) {
      if (incomplete()) return false;
      continue;
    }
    uint16_t crc = crc_accumulate(kCrcInit, std::span<const uint8_t>(p + 1, header - 1 + n));
    crc = crc_accumulate(crc, std::span<const uint8_t>(&known->crc_extra, 1));
    const uint16_t sent = static_cast<uint16_t>(p[header + n] | (p[header + n + 1] << 8));
    // An unknown incompatibility flag (other than signing) means a frame we must not read.
    const bool readable = !v2 || (p[2] & ~kSigned) == 0;
    if (crc != sent || !readable) {
      ++counts_.crc_errors;
      ++start_;
      ++counts_.skipped_bytes;
      continue;
    }
    frame.version = v2 ? 2 : 1;
    frame.seq = v2 ? p[4] : p[2];
    frame.system = v2 ? p[5] : p[3];
    frame.component = v2 ? p[6] : p[4];
    frame.id = id;
    frame.signed_frame = is_signed;
    frame.payload.assign(d->length, 0);  // truncated zeros restored
    std::copy_n(p + header, n, frame.payload.begin());
    frame.wire.clear();
    if (is_signed) {
      frame.wire.assign(p, p + header + n + kChecksum);
      std::copy_n(p + header + n + kChecksum, kSignature, frame.signature.begin());
    }
    start_ += total;
    ++counts_.frames;
    note_sequence(frame);
    return true;
  }
  return false;
}

void Parser::note_unknown(const uint8_t* p, size_t available) {
  const bool v2 = p[0] == kMagic2;
  const size_t total = (v2 ? kHeader2 : kHeader1) + p[1] + kChecksum + (v2 && (p[2] & kSigned) ? kSignature : 0);
  const bool whole = available == total || (available > total && (p[total] == kMagic2 || p[total] == kMagic1));
  if (!whole) return;
  const uint8_t system = v2 ? p[5] : p[3], component = v2 ? p[6] : p[4];
  const uint32_t id = v2 ? (p[7] | (p[8] << 8) | (p[9] << 16)) : p[5];
  for (UnknownFrames& u : unknown_frames_)
    if (u.system == system && u.component == component && u.id == id) return void(++u.count);
  if (unknown_frames_.size() < kMostUnknownKinds) unknown_frames_.push_back({system, component, id, 1});
}

void Parser::note_sequence(const Frame& frame) {
  const uint16_t sender = static_cast<uint16_t>(frame.system << 8 | frame.component);
  for (auto& [who, seq] : last_seq_)
    if (who == sender) {
      counts_.lost += static_cast<uint8_t>(frame.seq - seq - 1);
      seq = frame.seq;
      return;
    }
  last_seq_.emplace_back(sender, frame.seq);
}

}  // namespace mavlink
