#pragma once
/// Typed ports: a stage's handles on its inputs and outputs.
///
/// An input is connected (in the graph file) to at most one output; an output
/// feeds any number of inputs. What an input holds depends on its connection's
/// queue policy: `latest` (the default) keeps only the newest message; a bounded
/// queue keeps up to N, oldest first, and drops (and counts) when full.

#include <alight/message.hpp>

#include <cstddef>
#include <new>
#include <string_view>

namespace alight {

namespace detail {

/// Identity of a message type: its declared name and layout.
struct TypeInfo {
  std::string_view name;
  size_t size = 0;
  size_t align = 0;
  size_t envelope_size = 0;  // of Envelope<T>, the block a message travels in
  size_t envelope_align = 0;
};

template <Message T>
TypeInfo type_info_of() {
  return TypeInfo{T::kType, sizeof(T), alignof(T), sizeof(Envelope<T>), alignof(Envelope<T>)};
}

/// Fixed-size blocks for the messages of one output, recycled after the last
/// reader lets go: steady-state sending does not allocate. Acquired only by the
/// output's stage; returned from any thread.
class MessagePool {
 public:
  MessagePool(size_t block_size, size_t block_align);
  ~MessagePool();
  MessagePool(const MessagePool&) = delete;
  MessagePool& operator=(const MessagePool&) = delete;

  void* acquire();
  void give_back(void* block) noexcept;
  /// Preallocates until `n` blocks exist.
  void reserve(size_t n);
  size_t blocks() const;

 private:
  struct Impl;
  Impl* impl_;
};

/// Runtime side of an input port (defined in the framework library).
class InputPort {
 public:
  /// The newest message, taking everything pending; the last one taken when
  /// nothing is new; nullptr before the first.
  EnvelopeBase* latest();
  /// The oldest pending message as a new reference, or nullptr.
  EnvelopeBase* pop();
  /// Messages waiting that latest() or pop() have not taken.
  size_t pending() const;
  bool connected() const;

 protected:
  InputPort() = default;
  ~InputPort() = default;
};

/// Runtime side of an output port (defined in the framework library).
class OutputPort {
 public:
  MessagePool& pool();
  /// Sends `e` (holding one reference, which it takes) to every connected input.
  void publish(EnvelopeBase* e);
  bool connected() const;

 protected:
  OutputPort() = default;
  ~OutputPort() = default;
};

template <class T>
void destroy_envelope(EnvelopeBase* b) noexcept {
  auto* e = static_cast<Envelope<T>*>(b);
  MessagePool* pool = e->pool;
  e->~Envelope<T>();
  pool->give_back(e);
}

}  // namespace detail

/// A stage's input of messages of type T.
template <Message T>
class Input {
 public:
  Input() = default;
  explicit Input(detail::InputPort* port) : port_(port) {}

  /// The newest message received, or nullptr if none has arrived yet. Takes
  /// everything pending (older pending messages are passed over, not dropped).
  const T* latest() const {
    detail::EnvelopeBase* e = port_->latest();
    return e ? &static_cast<detail::Envelope<T>*>(e)->value : nullptr;
  }
  /// The newest message; the input must have received one (as the input that
  /// triggered this run always has). Throws std::logic_error otherwise.
  const T& get() const;
  /// The newest message as a Ref that may be kept beyond this run.
  Ref<T> latest_ref() const {
    detail::EnvelopeBase* e = port_->latest();
    if (e) e->retain();
    return Ref<T>::adopt(e);
  }
  /// The oldest message not yet taken, or an empty Ref. For queued connections:
  /// `while (auto m = in.pop()) use(*m);`
  Ref<T> pop() const { return Ref<T>::adopt(port_->pop()); }
  /// Whether messages arrived that this stage has not taken.
  bool fresh() const { return port_->pending() > 0; }
  size_t pending() const { return port_->pending(); }
  /// Whether the graph connects this input (optional inputs may be left open).
  bool connected() const { return port_->connected(); }

 private:
  detail::InputPort* port_ = nullptr;
};

[[noreturn]] void throw_no_message();

template <Message T>
const T& Input<T>::get() const {
  const T* v = latest();
  if (!v) throw_no_message();
  return *v;
}

/// A stage's output of messages of type T.
template <Message T>
class Output {
 public:
  Output() = default;
  explicit Output(detail::OutputPort* port) : port_(port) {}

  /// Sends `message` to every connected input. The framework sets header.seq
  /// and header.origins, and header.stamp if it is zero (to the release time).
  void send(T&& message) const {
    void* block = port_->pool().acquire();
    auto* e = new (block) detail::Envelope<T>(std::move(message));
    e->header = &e->value.header;
    e->destroy = &detail::destroy_envelope<T>;
    e->pool = &port_->pool();
    port_->publish(e);
  }
  void send(const T& message) const { send(T(message)); }
  /// Whether anything reads this output (a stage may skip work if not).
  bool connected() const { return port_->connected(); }

 private:
  detail::OutputPort* port_ = nullptr;
};

}  // namespace alight
