#include <alight/mcap.hpp>

#include <alight/checks.hpp>
#include <alight/version.hpp>

#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace alight::mcap {

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr size_t kMagicSize = 8;

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

void u8(std::string& s, uint8_t v) {
  s.push_back(static_cast<char>(v));
}
template <class T>
void le(std::string& s, T v) {
  for (size_t i = 0; i < sizeof(T); ++i)
    s.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff));
}
void str(std::string& s, const std::string& v) {
  le<uint32_t>(s, static_cast<uint32_t>(v.size()));
  s += v;
}
std::string record(uint8_t op, const std::string& content) {
  std::string r;
  u8(r, op);
  le<uint64_t>(r, content.size());
  return r + content;
}
std::string schema_record(const Schema& s) {
  std::string c;
  le<uint16_t>(c, s.id);
  str(c, s.name);
  str(c, s.encoding);
  str(c, s.data);
  return record(kSchema, c);
}
std::string string_map(const std::map<std::string, std::string>& values) {
  std::string map;
  for (auto& [k, v] : values) str(map, k), str(map, v);
  return map;
}
std::string channel_record(const Channel& ch) {
  std::string c;
  le<uint16_t>(c, ch.id);
  le<uint16_t>(c, ch.schema_id);
  str(c, ch.topic);
  str(c, ch.message_encoding);
  str(c, string_map(ch.metadata));
  return record(kChannel, c);
}

}  // namespace

uint32_t crc32(const void* data, size_t size, uint32_t crc) {
  static uint32_t table[256];
  static bool ready = [] {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
    return true;
  }();
  (void)ready;
  crc = ~crc;
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

// ---- Writer -------------------------------------------------------------------------------

Writer::~Writer() {
  if (file_) close();
}

void Writer::put(const std::string& bytes) {
  if (!file_ || failed_) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail();
  offset_ += bytes.size();
}

void Writer::fail() {
  if (!failed_) error_ = "cannot write '" + path_ + "': " + std::strerror(errno);
  failed_ = true;
}

void Writer::flush() {
  flush_chunk();
  if (file_ && !failed_ && std::fflush(file_) != 0) fail();
}

void Writer::add_metadata(const std::string& name,
                          const std::map<std::string, std::string>& values) {
  std::string c;
  str(c, name);
  str(c, string_map(values));
  put(record(kMetadata, c));
  ++metadata_count_;
}

std::optional<std::string> Writer::open(const std::string& path, const std::string& compression,
                                        const std::string& profile, size_t chunk_size,
                                        const std::string& library) {
  if (compression != "" && compression != "zstd")
    return "unknown compression '" + compression + "' (zstd or none)";
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) return "cannot write '" + path + "': " + std::strerror(errno);
  path_ = path;
  compression_ = compression;
  chunk_size_ = chunk_size;
  put(std::string(kMagic, kMagicSize));
  std::string h;
  str(h, profile);
  str(h, library);
  put(record(kHeader, h));
  return std::nullopt;
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                            const std::string& data) {
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  schemas_.push_back(s);
  schema_in_chunk_.push_back(false);
  return s.id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic,
                             const std::string& encoding,
                             const std::map<std::string, std::string>& metadata) {
  Channel c{static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, encoding, metadata};
  channels_.push_back(c);
  channel_in_chunk_.push_back(false);
  return c.id;
}

void Writer::write(const Message& m) {
  if (!file_ || m.channel_id == 0 || m.channel_id > channels_.size()) return;
  const Channel& ch = channels_[m.channel_id - 1];
  // A chunk is readable alone: the schema and channel of its messages come first in it.
  if (ch.schema_id && !schema_in_chunk_[ch.schema_id - 1]) {
    chunk_ += schema_record(schemas_[ch.schema_id - 1]);
    schema_in_chunk_[ch.schema_id - 1] = true;
  }
  if (!channel_in_chunk_[ch.id - 1]) {
    chunk_ += channel_record(ch);
    channel_in_chunk_[ch.id - 1] = true;
  }
  if (chunk_index_.empty() || chunk_.size() == 0)
    chunk_start_ = m.log_time, chunk_end_ = m.log_time;
  chunk_index_[m.channel_id].emplace_back(m.log_time, chunk_.size());
  std::string c;
  le<uint16_t>(c, m.channel_id);
  le<uint32_t>(c, m.sequence);
  le<uint64_t>(c, m.log_time);
  le<uint64_t>(c, m.publish_time);
  c += m.data;
  chunk_ += record(kMessage, c);
  chunk_start_ = std::min(chunk_start_, m.log_time);
  chunk_end_ = std::max(chunk_end_, m.log_time);
  start_ = std::min(start_, m.log_time);
  end_ = std::max(end_, m.log_time);
  ++message_count_;
  ++per_channel_[m.channel_id];
  if (chunk_.size() >= chunk_size_) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_index_.empty()) {
    chunk_.clear();
    return;
  }
  std::string records;
  if (compression_ == "zstd") {
    records.resize(ZSTD_compressBound(chunk_.size()));
    size_t n = ZSTD_compress(records.data(), records.size(), chunk_.data(), chunk_.size(), 3);
    if (ZSTD_isError(n)) failed_ = true, error_ = "zstd cannot compress a chunk", n = 0;
    records.resize(n);
  } else {
    records = chunk_;
  }
  std::string c;
  le<uint64_t>(c, chunk_start_);
  le<uint64_t>(c, chunk_end_);
  le<uint64_t>(c, chunk_.size());
  le<uint32_t>(c, crc32(chunk_.data(), chunk_.size()));
  str(c, compression_);
  le<uint64_t>(c, records.size());
  c += records;
  const uint64_t chunk_offset = offset_;
  std::string chunk_rec = record(kChunk, c);
  put(chunk_rec);
  const uint64_t index_start = offset_;
  std::map<uint16_t, uint64_t> index_offsets;
  for (auto& [channel, entries] : chunk_index_) {
    std::string m;
    le<uint16_t>(m, channel);
    std::string arr;
    for (auto& [t, off] : entries) le<uint64_t>(arr, t), le<uint64_t>(arr, off);
    le<uint32_t>(m, static_cast<uint32_t>(arr.size()));
    m += arr;
    index_offsets[channel] = offset_;
    put(record(kMessageIndex, m));
  }
  std::string ci;
  le<uint64_t>(ci, chunk_start_);
  le<uint64_t>(ci, chunk_end_);
  le<uint64_t>(ci, chunk_offset);
  le<uint64_t>(ci, chunk_rec.size());
  std::string map;
  for (auto& [channel, off] : index_offsets) le<uint16_t>(map, channel), le<uint64_t>(map, off);
  le<uint32_t>(ci, static_cast<uint32_t>(map.size()));
  ci += map;
  le<uint64_t>(ci, offset_ - index_start);
  str(ci, compression_);
  le<uint64_t>(ci, records.size());
  le<uint64_t>(ci, chunk_.size());
  chunk_indexes_ += record(kChunkIndex, ci);
  ++chunk_count_;
  chunk_.clear();
  chunk_index_.clear();
  std::fill(schema_in_chunk_.begin(), schema_in_chunk_.end(), false);
  std::fill(channel_in_chunk_.begin(), channel_in_chunk_.end(), false);
  // A whole chunk and its indexes leave the process's buffers: a kill loses at most the open chunk.
  if (file_ && !failed_ && std::fflush(file_) != 0) fail();
}

std::optional<std::string> Writer::close() {
  if (!file_) return std::nullopt;
  flush_chunk();
  std::string de;
  le<uint32_t>(de, 0);  // no data section CRC
  put(record(kDataEnd, de));

  // Summary: schemas, channels, statistics, chunk indexes; one group an opcode.
  const uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
  auto group = [&](uint8_t op, const std::string& bytes) {
    if (bytes.empty()) return;
    groups.emplace_back(op, summary_start + summary.size(), bytes.size());
    summary += bytes;
  };
  std::string s, c;
  for (const Schema& x : schemas_) s += schema_record(x);
  for (const Channel& x : channels_) c += channel_record(x);
  group(kSchema, s);
  group(kChannel, c);
  std::string st;
  le<uint64_t>(st, message_count_);
  le<uint16_t>(st, static_cast<uint16_t>(schemas_.size()));
  le<uint32_t>(st, static_cast<uint32_t>(channels_.size()));
  le<uint32_t>(st, 0);  // attachments
  le<uint32_t>(st, metadata_count_);
  le<uint32_t>(st, chunk_count_);
  le<uint64_t>(st, message_count_ ? start_ : 0);
  le<uint64_t>(st, message_count_ ? end_ : 0);
  std::string counts;
  for (auto& [ch, n] : per_channel_) le<uint16_t>(counts, ch), le<uint64_t>(counts, n);
  le<uint32_t>(st, static_cast<uint32_t>(counts.size()));
  st += counts;
  group(kStatistics, record(kStatistics, st));
  group(kChunkIndex, chunk_indexes_);
  const uint64_t offsets_start = summary_start + summary.size();
  std::string offsets;
  for (auto& [op, start, length] : groups) {
    std::string o;
    u8(o, op);
    le<uint64_t>(o, start);
    le<uint64_t>(o, length);
    offsets += record(kSummaryOffset, o);
  }
  std::string footer_head;
  u8(footer_head, kFooter);
  le<uint64_t>(footer_head, 8 + 8 + 4);
  le<uint64_t>(footer_head, summary_start);
  le<uint64_t>(footer_head, offsets_start);
  std::string covered = summary + offsets + footer_head;
  std::string footer = footer_head;
  le<uint32_t>(footer, crc32(covered.data(), covered.size()));
  put(summary);
  put(offsets);
  put(footer);
  put(std::string(kMagic, kMagicSize));
  bool ok = !failed_ && std::fflush(file_) == 0;
  ok = std::fclose(file_) == 0 && ok;
  file_ = nullptr;
  if (!ok) return error_.empty() ? "cannot write '" + path_ + "' (disk full?)" : error_;
  return std::nullopt;
}

// ---- Reader --------------------------------------------------------------------------------

namespace {

class Cursor {
 public:
  Cursor(const char* p, size_t n) : p_(p), n_(n) {}
  bool left(uint64_t k) const { return k <= n_ - pos_; }
  template <class T>
  T get() {
    need(sizeof(T));
    uint64_t v = 0;
    for (size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<uint64_t>(static_cast<unsigned char>(p_[pos_ + i])) << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string bytes(uint64_t k) {
    need(k);
    std::string s(p_ + pos_, k);
    pos_ += k;
    return s;
  }
  std::string string() { return bytes(get<uint32_t>()); }
  size_t pos() const { return pos_; }
  size_t size() const { return n_; }

 private:
  void need(uint64_t k) const {
    if (!left(k)) throw std::runtime_error("record ends early");
  }
  const char* p_;
  size_t n_;
  size_t pos_ = 0;
};

std::map<std::string, std::string> read_string_map(const std::string& map) {
  std::map<std::string, std::string> values;
  Cursor m(map.data(), map.size());
  while (m.left(4)) {
    std::string k = m.string();
    values[k] = m.string();
  }
  return values;
}

/// What parse_records() saw of the file's structure.
struct Seen {
  bool data_end = false;
  size_t end = 0;  // bytes of the data read, up to the end of the last whole record
};

Seen parse_records(std::string_view data, Contents& out, bool in_chunk, uint64_t& decompressed) {
  Cursor c(data.data(), data.size());
  Seen seen;
  while (c.left(9)) {
    const uint8_t op = c.get<uint8_t>();
    const uint64_t len = c.get<uint64_t>();
    if (!c.left(len)) {
      if (in_chunk) throw std::runtime_error("a record runs past the end of its chunk");
      return seen;  // the file is cut short: what was whole is read, read() says so
    }
    std::string body = c.bytes(len);
    Cursor r(body.data(), body.size());
    switch (op) {
      case kHeader:
        out.profile = r.string();
        out.library = r.string();
        break;
      case kSchema: {
        Schema s;
        s.id = r.get<uint16_t>();
        s.name = r.string();
        s.encoding = r.string();
        s.data = r.string();
        out.schemas[s.id] = s;
        break;
      }
      case kChannel: {
        Channel ch;
        ch.id = r.get<uint16_t>();
        ch.schema_id = r.get<uint16_t>();
        ch.topic = r.string();
        ch.message_encoding = r.string();
        ch.metadata = read_string_map(r.string());
        out.channels[ch.id] = ch;
        break;
      }
      case kMessage: {
        Message msg;
        msg.channel_id = r.get<uint16_t>();
        msg.sequence = r.get<uint32_t>();
        msg.log_time = r.get<uint64_t>();
        msg.publish_time = r.get<uint64_t>();
        msg.data = body.substr(r.pos());
        out.messages.push_back(std::move(msg));
        break;
      }
      case kChunk: {
        if (in_chunk) throw std::runtime_error("a chunk inside a chunk");
        r.get<uint64_t>();
        r.get<uint64_t>();
        const uint64_t size = r.get<uint64_t>();
        const uint32_t crc = r.get<uint32_t>();
        const std::string compression = r.string();
        std::string records = r.bytes(r.get<uint64_t>());
        std::string plain;
        if (compression.empty()) {
          if (size != records.size())
            throw std::runtime_error("an uncompressed chunk's sizes differ");
          plain = std::move(records);
        } else if (compression == "zstd") {
          if (size > kMaxChunkBytes)
            throw std::runtime_error("a chunk declares " + std::to_string(size) +
                                     " bytes decompressed, more than the " +
                                     std::to_string(kMaxChunkBytes) + " a chunk may hold");
          const unsigned long long framed =
              ZSTD_getFrameContentSize(records.data(), records.size());
          if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != size)
            throw std::runtime_error(
                "a zstd chunk declares " + std::to_string(size) + " bytes, its data " +
                (framed == ZSTD_CONTENTSIZE_ERROR ? std::string("is not zstd")
                                                  : "holds " + std::to_string(framed)));
          if (size > kMaxDecompressedBytes - decompressed)
            throw std::runtime_error("its chunks decompress to more than " +
                                     std::to_string(kMaxDecompressedBytes) + " bytes in all");
          decompressed += size;
          plain.resize(size);
          size_t n = ZSTD_decompress(plain.data(), plain.size(), records.data(), records.size());
          if (ZSTD_isError(n) || n != size)
            throw std::runtime_error("a zstd chunk does not decompress");
        } else {
          throw std::runtime_error("chunk compression '" + compression + "' is not supported");
        }
        if (crc && crc32(plain.data(), plain.size()) != crc)
          throw std::runtime_error("a chunk's CRC does not match");
        parse_records(plain, out, true, decompressed);
        break;
      }
      case kMetadata: {
        const std::string name = r.string();
        out.metadata[name] = read_string_map(r.string());
        break;
      }
      case kDataEnd:  // the summary repeats what the data section said
        seen.data_end = true;
        seen.end = c.pos();
        return seen;
      default:
        break;  // indexes, statistics, attachments, metadata: not needed to read
    }
    seen.end = c.pos();
  }
  return seen;
}

}  // namespace

std::optional<std::string> read(const std::string& path, Contents& out) {
  std::string reason;
  const std::optional<std::string> data = alight::read_file(path, kMaxFileBytes, reason);
  if (!data) return "cannot read '" + path + "': " + reason;
  return parse(*data, path, out);
}

std::optional<std::string> parse(std::string_view data, const std::string& path, Contents& out) {
  const std::string_view magic(kMagic, kMagicSize);
  if (data.size() > kMaxFileBytes)
    return "'" + path + "' is larger than " + std::to_string(kMaxFileBytes) + " bytes";
  if (data.substr(0, kMagicSize) != magic) return "'" + path + "' is not an MCAP file";
  Seen seen;
  uint64_t decompressed = 0;
  try {
    seen = parse_records(data.substr(kMagicSize), out, false, decompressed);
  } catch (const std::exception& e) {
    return "'" + path + "': " + e.what();
  }
  // A recorder that died leaves a file without its end: say so, keep what it holds.
  const bool ends_with_magic =
      data.size() >= 2 * kMagicSize && data.substr(data.size() - kMagicSize) == magic;
  const std::string cut = "'" + path + "' is cut short (a recording that did not finish?): ";
  if (!seen.data_end)
    out.warnings.push_back(cut + "it ends after byte " + std::to_string(kMagicSize + seen.end) +
                           " without its data end record; " + std::to_string(out.messages.size()) +
                           " messages read");
  else if (!ends_with_magic)
    out.warnings.push_back(cut +
                           "its data is whole but the summary and footer after it are missing");
  return std::nullopt;
}

}  // namespace alight::mcap
