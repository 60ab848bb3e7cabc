#pragma once
// Replay of a flight recording (docs/recording.md): the recorded messages in the order
// of their delivery in flight, sent on the ports of the stages they stand in for.

#include "engine.hpp"

#include <alight/mcap.hpp>
#include <alight/runtime.hpp>

#include <memory>
#include <string>
#include <vector>

namespace alight {

struct Recording::Impl {
  struct Channel {
    std::string port, type, layout;
    bool source = false;  // of a source stage of the recorded graph
  };
  struct Message {
    int64_t t_ns = 0;  // delivery, from the recorded run's start (while reading: its clock)
    size_t channel = 0;
    std::string data;
  };
  std::vector<std::string> files;
  std::vector<Channel> channels;  // of all files, by port
  std::vector<Message> messages;  // by delivery time, then file order
  std::vector<std::string> warnings;
  std::string clock;
  int64_t start_time_ns = 0;  // the recorded run's first release: stamps move back by this
  int64_t opened_ns = 0;      // the run's clock when its recording opened (alight.run)
  std::optional<int64_t> first_release_ns;  // from alight.end (not in a killed run's file)
  std::optional<int64_t> end_ns;  // where the recorded run ended, from its start (alight.end)
};

namespace detail {

/// The feed of `recording` into `engine`, whose replayed ports it fills. Returns nullptr
/// with the problem in `error` when a port's layout is not this build's.
std::unique_ptr<ReplayFeed> make_replay_feed(Engine& engine, const Recording& recording,
                                             std::string& error);

}  // namespace detail
}  // namespace alight
