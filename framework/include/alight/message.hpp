#pragma once
/// Messages: plain C++ value types that carry a Header.
///
/// A message type is any struct with a public `alight::Header header;` member and
/// a `static constexpr std::string_view kType` naming it (the name is what ports
/// are matched by when a graph loads, and what taps call the type):
///
///     struct Sample {
///       static constexpr std::string_view kType = "tutorial.Sample";
///       alight::Header header;
///       double value = 0;  ///< signal value [V]
///     };
///
/// Once sent, a message is immutable and shared by every reader: fan-out costs
/// one reference count per reader, never a copy. Readers hold it through
/// `alight::Ref<T>`, a reference-counted pointer to const.

#include <alight/time.hpp>

#include <array>
#include <atomic>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>

namespace alight {

/// One origin stamp: the measurement time of the message from path origin `source`
/// that this message derives from. `source` is 0 for an empty entry.
struct Origin {
  uint32_t source = 0;
  int64_t stamp_ns = 0;
};

inline constexpr int kMaxOrigins = 4;

/// The header every message carries.
struct Header {
  /// Time of the measurement this message comes from, in the run's clock. A stage
  /// that leaves it at zero gets the release time of the run that sent it.
  Time stamp;
  /// Per-output sequence number, from 1; set by the framework on send.
  uint64_t seq = 0;
  /// Origin stamps that end-to-end path latency is measured from; maintained by
  /// the framework (merged from the inputs a stage read), never by stages.
  std::array<Origin, kMaxOrigins> origins{};
};

/// What a type needs to travel through ports.
template <class T>
concept Message = std::movable<T> && requires(T m) {
  { m.header } -> std::same_as<Header&>;
  { T::kType } -> std::convertible_to<std::string_view>;
};

namespace detail {

class MessagePool;

/// The framework's part of a message in flight: reference count and the way back
/// to the pool its memory came from. Type-erased so that the runtime moves
/// messages without knowing their type.
struct EnvelopeBase {
  std::atomic<uint32_t> refs{1};
  Header* header = nullptr;
  void (*destroy)(EnvelopeBase*) = nullptr;  // runs ~T, returns the block to `pool`
  MessagePool* pool = nullptr;

  void retain() noexcept { refs.fetch_add(1, std::memory_order_relaxed); }
  void release() noexcept {
    if (refs.fetch_sub(1, std::memory_order_acq_rel) == 1) destroy(this);
  }
};

template <class T>
struct Envelope final : EnvelopeBase {
  explicit Envelope(T&& v) : value(std::move(v)) {}
  T value;
};

}  // namespace detail

/// A shared, immutable message, as readers hold it. Cheap to copy (one atomic
/// increment). Empty when default-constructed or when an input had nothing.
template <class T>
class Ref {
 public:
  Ref() = default;
  Ref(const Ref& o) noexcept : e_(o.e_) {
    if (e_) e_->retain();
  }
  Ref(Ref&& o) noexcept : e_(std::exchange(o.e_, nullptr)) {}
  Ref& operator=(Ref o) noexcept {
    std::swap(e_, o.e_);
    return *this;
  }
  ~Ref() {
    if (e_) e_->release();
  }

  const T* get() const noexcept { return e_ ? &static_cast<detail::Envelope<T>*>(e_)->value : nullptr; }
  const T& operator*() const noexcept { return *get(); }
  const T* operator->() const noexcept { return get(); }
  explicit operator bool() const noexcept { return e_ != nullptr; }

  /// Adopts one reference already held on `e` (runtime use).
  static Ref adopt(detail::EnvelopeBase* e) noexcept {
    Ref r;
    r.e_ = e;
    return r;
  }

 private:
  detail::EnvelopeBase* e_ = nullptr;
};

}  // namespace alight
