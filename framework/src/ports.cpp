// Ports, connections and what a stage declares.

#include "engine.hpp"
#include "tap_channel.hpp"

#include <cassert>
#include <cctype>
#include <cstdio>

namespace alight::detail {

const char* queue_policy_name(QueuePolicy p) {
  switch (p) {
    case QueuePolicy::kLatest: return "latest";
    case QueuePolicy::kDropOldest: return "drop_oldest";
    case QueuePolicy::kDropNewest: return "drop_newest";
  }
  return "?";
}

// ---- Connection ---------------------------------------------------------------

Connection::Connection(OutputPortImpl* f, InputPortImpl* t, QueuePolicy p, size_t d, bool del, Location w)
    : from(f), to(t), policy(p), depth(p == QueuePolicy::kLatest ? 1 : d), delayed(del), where(std::move(w)),
      slots_(new std::atomic<EnvelopeBase*>[depth]) {
  for (size_t i = 0; i < depth; ++i) slots_[i].store(nullptr, std::memory_order_relaxed);
}

Connection::~Connection() { clear(); }

void Connection::clear() {
  for (size_t i = 0; i < depth; ++i)
    if (EnvelopeBase* e = slots_[i].exchange(nullptr)) e->release();
  read_.store(write_.load());
}

Connection::PushResult Connection::push(EnvelopeBase* e, uint64_t& dropped_seq) {
  uint64_t w = write_.load(std::memory_order_relaxed);
  if (policy == QueuePolicy::kDropNewest) {
    if (w - read_.load(std::memory_order_acquire) >= depth) {
      dropped_seq = e->header->seq;
      e->release();
      return PushResult::kDropped;
    }
    slots_[w % depth].store(e, std::memory_order_release);
    write_.store(w + 1, std::memory_order_release);
    return PushResult::kOk;
  }
  // latest / drop_oldest: whoever exchanges a slot owns what it held, so the
  // writer may replace an unread message while the reader is taking another.
  EnvelopeBase* old = slots_[w % depth].exchange(e, std::memory_order_acq_rel);
  write_.store(w + 1, std::memory_order_release);
  if (!old) return PushResult::kOk;
  dropped_seq = old->header->seq;
  old->release();
  return policy == QueuePolicy::kLatest ? PushResult::kSuperseded : PushResult::kDropped;
}

EnvelopeBase* Connection::take() {
  uint64_t r = read_.load(std::memory_order_relaxed);
  uint64_t w = write_.load(std::memory_order_acquire);
  while (r < w) {
    if (w - r > depth) r = w - depth;  // the writer has overwritten older slots
    EnvelopeBase* e = slots_[r % depth].exchange(nullptr, std::memory_order_acq_rel);
    ++r;
    if (!e) continue;
    if (e->header->seq <= last_seq_) {
      // The writer lapped us between reading `write_` and the exchange: this
      // slot held a newer message than the ones after it. Keep order.
      bump(stale);
      e->release();
      continue;
    }
    last_seq_ = e->header->seq;
    read_.store(r, std::memory_order_release);
    return e;
  }
  read_.store(r, std::memory_order_release);
  return nullptr;
}

size_t Connection::pending() const {
  uint64_t w = write_.load(std::memory_order_acquire);
  uint64_t r = read_.load(std::memory_order_relaxed);
  uint64_t n = w - r;
  return n > depth ? depth : static_cast<size_t>(n);
}

// ---- Ports ----------------------------------------------------------------------

InputPortImpl::InputPortImpl(StageRuntime* s, std::string n, TypeInfo t, int i)
    : stage(s), name(std::move(n)), type_name(t.name), type{type_name, t.size, t.align, t.envelope_size, t.envelope_align}, index(i) {}

InputPortImpl::~InputPortImpl() { reset(); }

void InputPortImpl::reset() {
  if (current_) current_->release();
  current_ = nullptr;
}

void InputPortImpl::consumed(EnvelopeBase* e) {
  e->retain();
  if (current_) current_->release();
  current_ = e;
  stage->merge_origins(*e->header);
}

EnvelopeBase* InputPortImpl::latest_impl() {
  if (connection) {
    while (EnvelopeBase* e = connection->take()) {
      consumed(e);
      e->release();
    }
  }
  if (current_) stage->merge_origins(*current_->header);
  return current_;
}

EnvelopeBase* InputPortImpl::pop_impl() {
  if (!connection) return nullptr;
  EnvelopeBase* e = connection->take();
  if (e) consumed(e);
  return e;
}

OutputPortImpl::OutputPortImpl(StageRuntime* s, std::string n, TypeInfo t, int i)
    : stage(s), name(std::move(n)), type_name(t.name), type{type_name, t.size, t.align, t.envelope_size, t.envelope_align}, index(i),
      pool(t.envelope_size, t.envelope_align) {}

void OutputPortImpl::publish_impl(EnvelopeBase* e) {
  StageRuntime& s = *stage;
  Header& h = *e->header;
  if (!replayed) {  // a replayed message keeps the header it had in flight
    h.seq = ++seq;
    if (h.stamp.ns == 0) h.stamp = s.release;
    h.origins = s.run_origins;
    if (s.origin_id) merge_origin(h.origins, Origin{s.origin_id, h.stamp.ns});
  }
  if (!s.engine->scheduler) {
    // Sent outside a run (e.g. from the constructor): nobody can have it yet.
    e->release();
    return;
  }
  for (ArmedFault* f : drop_faults)
    if (f->strikes((s.release - s.engine->start_time).count())) {
      e->release();  // lost on the way: no reader and no tap sees it (its seq is skipped)
      return;
    }
  if (tap) {
    const int64_t sent = s.engine->scheduler->now().ns;
    for (TapChannel* t = tap; t; t = t->next) t->offer(e, sent);
  }
  s.engine->scheduler->deliver(*this, e);
}

void merge_origin(std::array<Origin, kMaxOrigins>& set, const Origin& o) {
  if (o.source == 0) return;
  Origin* empty = nullptr;
  Origin* oldest = &set[0];
  for (Origin& r : set) {
    if (r.source == o.source) {
      if (o.stamp_ns > r.stamp_ns) r.stamp_ns = o.stamp_ns;
      return;
    }
    if (r.source == 0 && !empty) empty = &r;
    if (r.stamp_ns < oldest->stamp_ns) oldest = &r;
  }
  if (empty) *empty = o;
  else if (o.stamp_ns > oldest->stamp_ns) *oldest = o;  // more origins than slots: keep the newest
}

void StageRuntime::merge_origins(const Header& h) {
  for (const Origin& o : h.origins) merge_origin(run_origins, o);
}

// ---- Public port entry points ----------------------------------------------------

EnvelopeBase* InputPort::latest() { return static_cast<InputPortImpl*>(this)->latest_impl(); }
EnvelopeBase* InputPort::pop() { return static_cast<InputPortImpl*>(this)->pop_impl(); }
size_t InputPort::pending() const { return static_cast<const InputPortImpl*>(this)->pending_impl(); }
bool InputPort::connected() const { return static_cast<const InputPortImpl*>(this)->connection != nullptr; }

MessagePool& OutputPort::pool() { return static_cast<OutputPortImpl*>(this)->pool; }
void OutputPort::publish(EnvelopeBase* e) { static_cast<OutputPortImpl*>(this)->publish_impl(e); }
bool OutputPort::connected() const {
  auto* self = static_cast<const OutputPortImpl*>(this);
  return !self->connections.empty() || self->tapped;
}

// ---- What a stage declares ---------------------------------------------------------

InputPortImpl* StageSpecImplCore::find_input(std::string_view n) const {
  for (auto& p : inputs)
    if (p->name == n) return p.get();
  return nullptr;
}
OutputPortImpl* StageSpecImplCore::find_output(std::string_view n) const {
  for (auto& p : outputs)
    if (p->name == n) return p.get();
  return nullptr;
}
ParamBase* StageSpecImplCore::find_param(std::string_view n) const {
  for (auto& p : params)
    if (p->name == n) return p.get();
  return nullptr;
}

static bool valid_port_name(std::string_view n) {
  if (n.empty()) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

InputPortImpl* StageSpecImplCore::add_input_impl(std::string_view n, TypeInfo t) {
  if (!valid_port_name(n)) problems.push_back("input name '" + std::string(n) + "' is not [A-Za-z0-9_]+");
  if (find_input(n) || find_output(n)) problems.push_back("port '" + std::string(n) + "' declared twice");
  inputs.push_back(std::make_unique<InputPortImpl>(stage_, std::string(n), t, static_cast<int>(inputs.size())));
  return inputs.back().get();
}

OutputPortImpl* StageSpecImplCore::add_output_impl(std::string_view n, TypeInfo t) {
  if (!valid_port_name(n)) problems.push_back("output name '" + std::string(n) + "' is not [A-Za-z0-9_]+");
  if (find_input(n) || find_output(n)) problems.push_back("port '" + std::string(n) + "' declared twice");
  outputs.push_back(std::make_unique<OutputPortImpl>(stage_, std::string(n), t, static_cast<int>(outputs.size())));
  return outputs.back().get();
}

InputPort* StageSpecImpl::add_input(std::string_view name, TypeInfo type) {
  return static_cast<StageSpecImplCore*>(this)->add_input_impl(name, type);
}
OutputPort* StageSpecImpl::add_output(std::string_view name, TypeInfo type) {
  return static_cast<StageSpecImplCore*>(this)->add_output_impl(name, type);
}
void StageSpecImpl::set_input_optional(InputPort* port) { static_cast<InputPortImpl*>(port)->optional = true; }
void StageSpecImpl::set_input_doc(InputPort* port, std::string_view doc) {
  static_cast<InputPortImpl*>(port)->doc = doc;
}
void StageSpecImpl::set_output_doc(OutputPort* port, std::string_view doc) {
  static_cast<OutputPortImpl*>(port)->doc = doc;
}
void StageSpecImpl::add_param(std::unique_ptr<ParamBase> param) {
  auto* self = static_cast<StageSpecImplCore*>(this);
  if (self->find_param(param->name)) self->problems.push_back("parameter '" + param->name + "' declared twice");
  self->params.push_back(std::move(param));
}

}  // namespace alight::detail
