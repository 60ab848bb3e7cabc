#pragma once
// `alight-ground foxglove`: a Foxglove WebSocket server (protocol foxglove.websocket.v1)
// that relays the live topics: serverInfo on connect, one advertised channel a topic
// whose schema is known (OMG IDL, messages in CDR), subscribe and unsubscribe, and
// binary message-data frames.

#include "ground.hpp"

#include <optional>
#include <string>

namespace alight::ground {

struct FoxgloveOptions {
  std::string address = "127.0.0.1";
  int port = 8765;  // 0: any free port (printed)
  double duration_s = 0;  // 0: until SIGINT/SIGTERM
};

/// Runs the server over `ground` until the duration or a stop signal. Returns the exit code.
int run_foxglove(Ground& ground, const FoxgloveOptions& options, const std::atomic<bool>& stop);

}  // namespace alight::ground
