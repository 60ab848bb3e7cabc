#pragma once
/// What a stage's start() and process() return.

#include <string>
#include <utility>

namespace alight {

/// The outcome of one call into a stage. Expected failures (no pad in this frame,
/// a sensor sample out of range) are `error`: the monitor counts and logs them and
/// the stage's `on_error` policy decides what follows. `finished` asks the graph
/// to stop cleanly, as a sink does when it has seen enough.
class [[nodiscard]] Status {
 public:
  enum class Code { kOk, kError, kFinished };

  static Status ok() { return Status(Code::kOk, {}); }
  static Status error(std::string message) { return Status(Code::kError, std::move(message)); }
  static Status finished(std::string reason = {}) { return Status(Code::kFinished, std::move(reason)); }

  bool is_ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  Code code_;
  std::string message_;
};

}  // namespace alight
