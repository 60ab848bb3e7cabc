#pragma once
/// Record codecs: how a message type is written to a flight recording and read back
/// (docs/recording.md). Unlike a tap codec (alight/tap.hpp), which maps a message to a
/// ROS type and may leave fields out, a record codec is lossless: the header (stamp,
/// seq, origins) and every field, bit for bit, so that a replay feeds downstream stages
/// exactly what the flight fed them.
///
/// A plugin lists a message's fields once, in order, in a function found by
/// argument-dependent lookup; the same list writes, reads and describes the encoding:
///
///     template <class Io> void record_fields(Io& io, landing::PtuState& m) {
///       io(m.pan_rad, "pan_rad"), io(m.tilt_rad, "tilt_rad");
///     }
///     ALIGHT_PLUGIN_RECORD_CODECS("landing_taps", ALIGHT_RECORD_CODEC(landing::PtuState))
///
/// The description (the layout: "header.v1; f64 pan_rad; f64 tilt_rad") is stored with
/// every recording. A reader whose layout of the type differs (a field added, removed,
/// retyped or renamed) refuses the recording rather than misread it.
///
/// Fields may be bool, integers, floating point, enums, std::string, std::vector and
/// C arrays of numbers, and fixed-size matrices (Eigen's Matrix; a quaternion as its
/// coeffs()). Numbers are written in the machine's byte order, which must be little endian.

#include <alight/message.hpp>
#include <alight/plugin.hpp>
#include <alight/port.hpp>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#define ALIGHT_RECORD_CODECS_SYMBOL "alight_plugin_record_codecs_v1"

extern "C" {

/// One message type a plugin knows how to record and replay.
struct alight_record_codec {
  const char* message_type;  ///< the C++ type's kType
  size_t message_size;       ///< sizeof the C++ type, checked against the recorded port
  size_t message_align;      ///< alignof the C++ type
  size_t envelope_size;      ///< of the block a message travels in (a replayed port's pool)
  size_t envelope_align;
  /// The encoding: the header's version, then every field's type and name, in order.
  const char* layout;
  /// Writes `message` (a T) into `out`. Returns the bytes written, or, when they do not
  /// fit in `capacity`, the bytes needed (a number larger than `capacity`). Never throws.
  size_t (*encode)(const void* message, unsigned char* out, size_t capacity);
  /// Reads `size` bytes into `message` (a T). False unless they hold exactly one T of
  /// this layout. Never throws.
  bool (*decode)(const unsigned char* data, size_t size, void* message);
  /// Decodes and sends the message on `port` (an alight::detail::OutputPort of T), its
  /// stamps (header and origins) moved `shift_ns` earlier. False as decode. Never throws.
  bool (*send)(const unsigned char* data, size_t size, int64_t shift_ns, void* port);
};

struct alight_record_codec_table {
  uint32_t abi_version;  ///< ALIGHT_ABI_VERSION
  const char* plugin;
  size_t count;
  const alight_record_codec* codecs;
};

}  // extern "C"

namespace alight::record {

static_assert(std::endian::native == std::endian::little, "recordings are little endian");

/// The header's part of every layout; a new header layout gets a new version.
inline constexpr const char* kHeaderLayout = "header.v1";

template <class F>
concept FixedMatrix = requires(F f) {
  typename F::Scalar;
  requires F::RowsAtCompileTime >
  0 && F::ColsAtCompileTime > 0;
  f.data();
};

template <class F>
constexpr const char* number_name() {
  if constexpr (std::is_same_v<F, bool>)
    return "bool";
  else if constexpr (std::is_floating_point_v<F>)
    return sizeof(F) == 4 ? "f32" : "f64";
  else if constexpr (std::is_signed_v<F>)
    return sizeof(F) == 1 ? "i8" : sizeof(F) == 2 ? "i16" : sizeof(F) == 4 ? "i32" : "i64";
  else
    return sizeof(F) == 1 ? "u8" : sizeof(F) == 2 ? "u16" : sizeof(F) == 4 ? "u32" : "u64";
}

template <class F>
concept Number = std::is_arithmetic_v<F>;

/// Writes fields, appending to `out`.
struct Writer {
  std::string& out;
  void raw(const void* p, size_t n) { out.append(static_cast<const char*>(p), n); }
  template <class F>
  void operator()(const F& f, const char*) {
    if constexpr (Number<F> || std::is_enum_v<F>) {
      raw(&f, sizeof f);
    } else if constexpr (std::is_array_v<F>) {
      raw(f, sizeof f);
    } else if constexpr (FixedMatrix<F>) {
      raw(f.data(), sizeof(typename F::Scalar) * F::RowsAtCompileTime * F::ColsAtCompileTime);
    } else {  // std::vector of numbers, std::string: a count, then the elements
      const uint64_t n = f.size();
      raw(&n, sizeof n);
      raw(f.data(), n * sizeof(typename F::value_type));
    }
  }
};

/// Reads fields; `ok` turns false at the first field that does not fit.
struct Reader {
  const unsigned char* p;
  size_t left;
  bool ok = true;
  bool raw(void* dst, size_t n) {
    if (!ok || n > left) return ok = false;
    if (n) std::memcpy(dst, p, n);
    p += n, left -= n;
    return true;
  }
  template <class F>
  void operator()(F& f, const char*) {
    if constexpr (std::is_same_v<F, bool>) {
      unsigned char b = 0;
      if (raw(&b, 1) && b > 1) ok = false;  // no other byte is a bool
      f = b == 1;
    } else if constexpr (Number<F> || std::is_enum_v<F>) {
      raw(&f, sizeof f);
    } else if constexpr (std::is_array_v<F>) {
      raw(f, sizeof f);
    } else if constexpr (FixedMatrix<F>) {
      raw(f.data(), sizeof(typename F::Scalar) * F::RowsAtCompileTime * F::ColsAtCompileTime);
    } else {
      uint64_t n = 0;
      // A count is checked against the bytes there are before anything is allocated for it.
      if (!raw(&n, sizeof n) || n > left / sizeof(typename F::value_type)) {
        ok = false;
        return;
      }
      f.resize(n);
      raw(f.data(), n * sizeof(typename F::value_type));
    }
  }
};

/// Describes fields: "; f64 pan_rad".
struct Describer {
  std::string& out;
  template <class F>
  void operator()(const F&, const char* name) {
    out += "; ";
    if constexpr (Number<F>) {
      out += number_name<F>();
    } else if constexpr (std::is_enum_v<F>) {
      out += std::string("enum<") + number_name<std::underlying_type_t<F>>() + ">";
    } else if constexpr (std::is_array_v<F>) {
      out += std::string(number_name<std::remove_all_extents_t<F>>()) + "[" +
             std::to_string(std::extent_v<F>) + "]";
    } else if constexpr (FixedMatrix<F>) {
      out += std::string(number_name<typename F::Scalar>()) + "[" +
             std::to_string(F::RowsAtCompileTime) + "x" + std::to_string(F::ColsAtCompileTime) +
             "]";
    } else if constexpr (std::is_same_v<F, std::string>) {
      out += "str";
    } else {
      out += std::string("vec<") + number_name<typename F::value_type>() + ">";
    }
    out += " ";
    out += name;
  }
};

template <class Io>
void header_fields(Io& io, Header& h) {
  io(h.stamp.ns, "stamp"), io(h.seq, "seq");
  for (Origin& o : h.origins) io(o.source, "origin.source"), io(o.stamp_ns, "origin.stamp_ns");
}

template <Message T>
const char* layout() {
  static const std::string text = [] {
    std::string s = kHeaderLayout;
    Describer d{s};
    T m{};
    record_fields(d, m);
    return s;
  }();
  return text.c_str();
}

template <Message T>
size_t encode(const void* message, unsigned char* out, size_t capacity) noexcept {
  try {
    thread_local std::string bytes;
    bytes.clear();
    Writer w{bytes};
    // The writer only reads: the fields' list takes them as non-const to serve reading too.
    T& m = const_cast<T&>(*static_cast<const T*>(message));
    header_fields(w, m.header);
    record_fields(w, m);
    if (bytes.size() <= capacity) std::memcpy(out, bytes.data(), bytes.size());
    return bytes.size();
  } catch (...) {
    return 0;
  }
}

template <Message T>
bool decode(const unsigned char* data, size_t size, void* message) noexcept {
  try {
    T& m = *static_cast<T*>(message);
    Reader r{data, size};
    header_fields(r, m.header);
    record_fields(r, m);
    return r.ok && r.left == 0;
  } catch (...) {
    return false;
  }
}

template <Message T>
bool send(const unsigned char* data, size_t size, int64_t shift_ns, void* port) noexcept {
  try {
    T m{};
    if (!decode<T>(data, size, &m)) return false;
    m.header.stamp.ns -= shift_ns;
    for (Origin& o : m.header.origins)
      if (o.source) o.stamp_ns -= shift_ns;
    Output<T>(static_cast<detail::OutputPort*>(port)).send(std::move(m));
    return true;
  } catch (...) {
    return false;
  }
}

}  // namespace alight::record

/// The record codec of CPP_TYPE, whose fields `record_fields(io, CPP_TYPE&)` lists.
#define ALIGHT_RECORD_CODEC(CPP_TYPE)                                                        \
  alight_record_codec {                                                                      \
    CPP_TYPE::kType.data(), sizeof(CPP_TYPE), alignof(CPP_TYPE),                             \
        sizeof(::alight::detail::Envelope<CPP_TYPE>),                                        \
        alignof(::alight::detail::Envelope<CPP_TYPE>), ::alight::record::layout<CPP_TYPE>(), \
        &::alight::record::encode<CPP_TYPE>, &::alight::record::decode<CPP_TYPE>,            \
        &::alight::record::send<CPP_TYPE>                                                    \
  }

/// The record codec table of a plugin (at most one a plugin).
#define ALIGHT_PLUGIN_RECORD_CODECS(PLUGIN_NAME, ...)                                             \
  extern "C" __attribute__((visibility("default"))) const alight_record_codec_table*              \
  alight_plugin_record_codecs_v1() {                                                              \
    static const alight_record_codec kCodecs[] = {__VA_ARGS__};                                   \
    static const alight_record_codec_table kTable{ALIGHT_ABI_VERSION, PLUGIN_NAME,                \
                                                  sizeof(kCodecs) / sizeof(kCodecs[0]), kCodecs}; \
    return &kTable;                                                                               \
  }
