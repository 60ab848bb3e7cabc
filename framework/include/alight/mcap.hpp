#pragma once
/// MCAP files (https://mcap.dev/spec), written and read to the specification: magic,
/// header (no profile, or "ros2"), schemas (OMG IDL "omgidl", ROS 2 .msg "ros2msg"
/// under the ros2 profile, or alight's record layouts), channels, metadata records,
/// messages in chunks (uncompressed or zstd) each followed by its message indexes,
/// a chunk index, statistics and the other summary records, summary offsets, footer.
/// One library for the ground tool (alight-ground record) and the onboard recorder
/// (docs/recording.md). A chunk goes to the file (fflush) as soon as it is complete,
/// so that a process killed mid-run leaves a file readable up to its last chunk.

#include <alight/version.hpp>

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace alight::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name, encoding;
  std::string data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;      // [ns since the Unix epoch]: when it was received
  uint64_t publish_time = 0;  // [ns]: when it was sent (the writer's source timestamp)
  std::string data;
};

inline constexpr const char* kGroundLibrary = "alight-ground " ALIGHT_VERSION;

class Writer {
 public:
  /// `compression`: "" or "zstd". `chunk_size`: uncompressed bytes a chunk.
  Writer() = default;
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Opens `path` and writes magic and header, with `profile` ("": none; "ros2": the
  /// caller writes ros2msg schemas and offered_qos_profiles, as the registry says).
  /// Returns the problem, or nothing.
  /// `library` names the writer in the header.
  std::optional<std::string> open(const std::string& path, const std::string& compression = "zstd",
                                  const std::string& profile = "", size_t chunk_size = 1 << 20,
                                  const std::string& library = kGroundLibrary);
  /// A metadata record (name and string pairs), written at once, outside any chunk.
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& values);
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata);
  void write(const Message& m);
  /// Ends the open chunk now and hands the file's bytes to the system: what was
  /// written survives the process (a time limit on what a crash may lose).
  void flush();
  /// Whether a write failed (disk full, device gone); error() says why.
  bool failed() const { return failed_; }
  const std::string& error() const { return error_; }
  /// Bytes written to the file so far, and in the open chunk (not yet written).
  uint64_t bytes() const { return offset_; }
  size_t pending_bytes() const { return chunk_.size(); }
  /// Flushes the last chunk, writes the summary and footer, closes. Returns the problem, or
  /// nothing.
  std::optional<std::string> close();
  uint64_t message_count() const { return message_count_; }

 private:
  void flush_chunk();
  void put(const std::string& bytes);
  void fail();

  FILE* file_ = nullptr;
  std::string path_;
  std::string compression_;
  size_t chunk_size_ = 0;
  uint64_t offset_ = 0;  // bytes written to the file
  bool failed_ = false;
  std::string error_;
  uint32_t metadata_count_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<bool> schema_in_chunk_, channel_in_chunk_;  // by id - 1: written in the current chunk
  // The open chunk.
  std::string chunk_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>>
      chunk_index_;  // channel -> (log_time, offset)
  // For the summary.
  std::string chunk_indexes_;
  uint32_t chunk_count_ = 0;
  uint64_t message_count_ = 0, start_ = UINT64_MAX, end_ = 0;
  std::map<uint16_t, uint64_t> per_channel_;
};

/// Everything of a file, in file order.
struct Contents {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::vector<Message> messages;
  std::string profile, library;
  /// Metadata records by name.
  std::map<std::string, std::map<std::string, std::string>> metadata;
  /// What is wrong but did not stop the reading: a file cut short (no data
  /// end record, no footer: a recorder that died), said with the path.
  std::vector<std::string> warnings;
};

/// The largest file read [bytes], and the most a chunk may hold decompressed
/// (the writer here makes 1 MiB chunks); every size a file declares is bounded
/// by these and by the file's own size before anything is allocated for it.
inline constexpr size_t kMaxFileBytes = size_t{1} << 30;
inline constexpr size_t kMaxChunkBytes = size_t{64} << 20;
inline constexpr uint64_t kMaxDecompressedBytes = uint64_t{2} << 30;  // all chunks of a file

/// Reads every record of the regular file `path` (chunks decompressed and
/// their CRCs checked). Returns the problem, with the path, or nothing.
std::optional<std::string> read(const std::string& path, Contents& out);
/// The same of a file's bytes `data` (at most kMaxFileBytes), named `path` in the problem and
/// warnings.
std::optional<std::string> parse(std::string_view data, const std::string& path, Contents& out);

uint32_t crc32(const void* data, size_t size, uint32_t crc = 0);

}  // namespace alight::mcap
