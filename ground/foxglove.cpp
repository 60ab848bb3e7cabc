#include "foxglove.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

namespace alight::ground {

namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct Channel {
  uint32_t id = 0;
  std::string topic, dds_type, schema_name, schema;
};

struct Client {
  std::map<uint32_t, uint32_t> subscriptions;  // subscription id -> channel id
};

class Relay {
 public:
  explicit Relay(Ground& ground) : ground_(ground) {
    server_.clear_access_channels(websocketpp::log::alevel::all);
    server_.clear_error_channels(websocketpp::log::elevel::all);
    server_.init_asio();
    server_.set_reuse_addr(true);
    server_.set_validate_handler([this](Hdl h) { return validate(h); });
    server_.set_open_handler([this](Hdl h) { opened(h); });
    server_.set_close_handler([this](Hdl h) { clients_.erase(h); });
    server_.set_fail_handler([this](Hdl h) { clients_.erase(h); });
    server_.set_message_handler([this](Hdl h, Server::message_ptr m) { message(h, m); });
  }

  std::optional<std::string> listen(const std::string& address, int port, int& bound) {
    websocketpp::lib::error_code ec;
    websocketpp::lib::asio::error_code aec;
    auto addr = websocketpp::lib::asio::ip::address::from_string(address, aec);
    if (aec) return "'" + address + "' is not an IP address";
    server_.listen(websocketpp::lib::asio::ip::tcp::endpoint(addr, static_cast<unsigned short>(port)), ec);
    if (ec) return "cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message();
    server_.start_accept(ec);
    if (ec) return "cannot accept connections: " + ec.message();
    auto ep = server_.get_local_endpoint(aec);
    bound = aec ? port : ep.port();
    thread_ = std::thread([this] { server_.run(); });
    return std::nullopt;
  }

  void stop() {
    server_.get_io_service().post([this] {
      websocketpp::lib::error_code ec;
      server_.stop_listening(ec);
      for (auto& [h, c] : clients_) server_.close(h, websocketpp::close::status::going_away, "server stopping", ec);
      clients_.clear();
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }

  /// Main thread: advertises topics whose schema became known.
  void refresh() {
    std::vector<Channel> fresh;
    for (const TopicInfo& t : ground_.topics()) {
      if (t.writers == 0 || t.topic == dds::kSchemaTopic || known_.count(t.topic)) continue;
      auto s = ground_.schema(t.dds_type);
      if (!s) continue;
      Channel c{next_id_++, t.topic, t.dds_type, s->schema_name, s->text};
      known_.insert(t.topic);
      fresh.push_back(c);
    }
    if (fresh.empty()) return;
    server_.get_io_service().post([this, fresh] {
      for (const Channel& c : fresh) channels_[c.id] = c, by_topic_[c.topic] = c.id;
      std::string msg = advertise(fresh);
      for (auto& [h, client] : clients_) send_text(h, msg);
    });
  }

  /// Any thread: a sample from DDS.
  void sample(Sample&& s) {
    auto p = std::make_shared<Sample>(std::move(s));
    server_.get_io_service().post([this, p] {
      auto it = by_topic_.find(p->topic);
      if (it == by_topic_.end()) return;
      const uint32_t channel = it->second;
      for (auto& [h, client] : clients_) {
        for (auto& [sub, ch] : client.subscriptions) {
          if (ch != channel) continue;
          std::string frame;
          frame.reserve(13 + p->data.size());
          frame.push_back(0x01);
          for (int i = 0; i < 4; ++i) frame.push_back(static_cast<char>((sub >> (8 * i)) & 0xff));
          const uint64_t t = static_cast<uint64_t>(p->recv_ns);
          for (int i = 0; i < 8; ++i) frame.push_back(static_cast<char>((t >> (8 * i)) & 0xff));
          frame.append(reinterpret_cast<const char*>(p->data.data()), p->data.size());
          websocketpp::lib::error_code ec;
          server_.send(h, frame, websocketpp::frame::opcode::binary, ec);
          ++sent_;
        }
      }
    });
  }

  uint64_t sent() const { return sent_; }

 private:
  bool validate(Hdl h) {
    auto con = server_.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    }
    con->set_status(websocketpp::http::status_code::bad_request);
    con->set_body(std::string("this server speaks ") + kSubprotocol + " only");
    return false;
  }

  void opened(Hdl h) {
    clients_[h] = Client{};
    nlohmann::json info = {{"op", "serverInfo"},
                           {"name", "alight-ground"},
                           {"capabilities", nlohmann::json::array()},
                           {"supportedEncodings", nlohmann::json::array()},
                           {"metadata", nlohmann::json::object()},
                           {"sessionId", std::to_string(wall_ns())}};
    send_text(h, info.dump());
    std::vector<Channel> all;
    for (auto& [id, c] : channels_) all.push_back(c);
    if (!all.empty()) send_text(h, advertise(all));
  }

  void message(Hdl h, Server::message_ptr m) {
    auto it = clients_.find(h);
    if (it == clients_.end()) return;
    if (m->get_opcode() != websocketpp::frame::opcode::text) {
      status(h, 1, "binary client messages are not supported (no client publishing)");
      return;
    }
    auto j = nlohmann::json::parse(m->get_payload(), nullptr, false);
    if (j.is_discarded() || !j.contains("op")) {
      status(h, 2, "not a JSON message with an op");
      return;
    }
    const std::string op = j.value("op", "");
    if (op == "subscribe") {
      for (auto& s : j.value("subscriptions", nlohmann::json::array())) {
        uint32_t id = s.value("id", 0u), channel = s.value("channelId", 0u);
        if (!channels_.count(channel)) {
          status(h, 1, "no channel " + std::to_string(channel));
          continue;
        }
        it->second.subscriptions[id] = channel;
      }
    } else if (op == "unsubscribe") {
      for (auto& id : j.value("subscriptionIds", nlohmann::json::array())) it->second.subscriptions.erase(id.get<uint32_t>());
    } else {
      status(h, 1, "unsupported operation '" + op + "' (this server only relays)");
    }
  }

  void status(Hdl h, int level, const std::string& text) {
    send_text(h, nlohmann::json{{"op", "status"}, {"level", level}, {"message", text}}.dump());
  }

  static std::string advertise(const std::vector<Channel>& cs) {
    nlohmann::json a = nlohmann::json::array();
    for (const Channel& c : cs)
      a.push_back({{"id", c.id},
                   {"topic", c.topic},
                   {"encoding", "cdr"},
                   {"schemaName", c.schema_name},
                   {"schema", c.schema},
                   {"schemaEncoding", "omgidl"}});
    return nlohmann::json{{"op", "advertise"}, {"channels", a}}.dump();
  }

  void send_text(Hdl h, const std::string& text) {
    websocketpp::lib::error_code ec;
    server_.send(h, text, websocketpp::frame::opcode::text, ec);
  }

  Ground& ground_;
  Server server_;
  std::thread thread_;
  // io thread's:
  std::map<Hdl, Client, std::owner_less<Hdl>> clients_;
  std::map<uint32_t, Channel> channels_;
  std::map<std::string, uint32_t> by_topic_;
  uint64_t sent_ = 0;
  // main thread's:
  std::set<std::string> known_;
  uint32_t next_id_ = 1;
};

}  // namespace

int run_foxglove(Ground& ground, const FoxgloveOptions& o, const std::atomic<bool>& stop) {
  Relay relay(ground);
  int port = 0;
  if (auto err = relay.listen(o.address, o.port, port)) {
    std::fprintf(stderr, "alight-ground foxglove: %s\n", err->c_str());
    return 1;
  }
  std::printf("alight-ground foxglove: listening on ws://%s:%d (open it in Foxglove: Open connection, Foxglove WebSocket)\n",
              o.address.c_str(), port);
  std::fflush(stdout);
  ground.subscribe({}, [&relay](Sample&& s) { relay.sample(std::move(s)); });
  const auto start = std::chrono::steady_clock::now();
  while (!stop.load()) {
    ground.poll();
    relay.refresh();
    if (o.duration_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(o.duration_s)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ground.close();  // no more samples into the relay
  relay.stop();
  std::printf("alight-ground foxglove: sent %llu messages\n", static_cast<unsigned long long>(relay.sent()));
  return 0;
}

}  // namespace alight::ground
