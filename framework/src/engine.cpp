#include "engine.hpp"

#include <cstdio>
#include <filesystem>

namespace alight::detail {

uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

uint64_t hash_name(std::string_view s) {
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

StageRuntime::StageRuntime(Engine* e, int i, std::string n) : engine(e), index(i), name(std::move(n)) {}

StageRuntime::~StageRuntime() {
  if (stage) type_entry->destroy(stage);
}

Engine::Engine() = default;

Engine::~Engine() {
  // Messages live in the pools of the outputs that sent them: let go of every
  // reference (connections, inputs, then the stages' own) before any pool goes.
  for (auto& c : connections) c->clear();
  for (auto& s : stages)
    for (auto& in : s->spec.inputs) in->reset();
  for (auto& s : stages) {
    if (s->stage) s->type_entry->destroy(s->stage);
    s->stage = nullptr;
  }
  connections.clear();
  stages.clear();
}

StageRuntime* Engine::find_stage(std::string_view n) const {
  for (auto& s : stages)
    if (s->name == n) return s.get();
  return nullptr;
}

void Engine::seed_stages() {
  for (auto& s : stages) {
    s->seed = mix64(seed ^ hash_name(s->name));
    s->rng.seed(s->seed);
  }
}

void Engine::record_drop(Connection& c, uint64_t dropped_seq, Time now) {
  StageRuntime& writer = *c.from->stage;
  Event e{EventKind::kDrop, c.to->stage->index, c.to->index};
  e.run = writer.runs;
  e.end_ns = now.ns;
  e.value = static_cast<int64_t>(dropped_seq);
  e.limit = static_cast<int64_t>(c.depth);
  writer.log_event(e);
}

void RunControl::request_stop(std::string reason, int exit_code) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stop_.load(std::memory_order_relaxed)) return;  // the first reason stands
  reason_ = std::move(reason);
  exit_code_ = exit_code;
  stop_.store(true, std::memory_order_release);
}

std::string RunControl::reason() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reason_;
}

int RunControl::exit_code() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return exit_code_;
}

// ---- Context ------------------------------------------------------------------------

Time ContextImpl::now() const { return stage_->engine->scheduler ? stage_->engine->scheduler->now() : Time{}; }
Time ContextImpl::release_time() const { return stage_->release; }
uint64_t ContextImpl::run_index() const { return stage_->runs; }
std::string_view ContextImpl::stage_name() const { return stage_->name; }
ClockKind ContextImpl::clock() const {
  return stage_->engine->scheduler ? stage_->engine->scheduler->kind() : stage_->engine->clock;
}
std::mt19937_64& ContextImpl::rng() { return stage_->rng; }
uint64_t ContextImpl::seed() const { return stage_->seed; }

std::string ContextImpl::resolve_path(std::string_view path) const {
  std::filesystem::path p(path);
  if (p.is_absolute() || path.empty()) return std::string(path);
  return (std::filesystem::path(stage_->base_dir) / p).lexically_normal().string();
}

void ContextImpl::request_stop(std::string_view reason) {
  stage_->engine->control.request_stop("stage '" + stage_->name + "' asked to stop" +
                                           (reason.empty() ? "" : ": " + std::string(reason)),
                                       kExitOk);
}

static void say(const StageRuntime& s, const char* level, std::string_view message) {
  double t = s.engine->scheduler ? (s.engine->scheduler->now() - s.engine->start_time).count() * 1e-9 : 0.0;
  std::fprintf(stderr, "[%10.3f] %s%s: %.*s\n", t, level, s.name.c_str(), static_cast<int>(message.size()),
               message.data());
}

void ContextImpl::info(std::string_view message) { say(*stage_, "", message); }
void ContextImpl::warn(std::string_view message) { say(*stage_, "warning: ", message); }

}  // namespace alight::detail
