// `alight mavlink`: listen on a MAVLink link and say what arrives — the check
// of an autopilot's wiring before a graph flies on it.

#include <mavlink/codec.hpp>
#include <mavlink/dialect.hpp>
#include <mavlink/signing.hpp>
#include <mavlink/transport.hpp>

#include <alight/cli_checks.hpp>
#include <alight/plugin.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <tuple>

namespace mavlink {
namespace {

constexpr int kExitOk = 0, kExitBadInput = 1, kExitUsage = 2;

struct Seen {
  uint64_t count = 0;
  int64_t first_ns = 0, last_ns = 0;
};

/// `--key-from-passphrase`: the key a ground station makes of the passphrase
/// on the first line of standard input, in hex on standard output.
int key_from_passphrase_main() {
  std::string line;
  std::getline(std::cin, line);
  if (line.ends_with('\r')) line.pop_back();
  if (line.empty()) {
    std::fprintf(stderr, "alight mavlink --key-from-passphrase: no passphrase on standard input\n");
    return kExitUsage;
  }
  for (const uint8_t b : key_from_passphrase(line)) std::printf("%02x", b);
  std::printf("\n");
  return kExitOk;
}

}  // namespace

int inspect_main(int argc, char** argv) {
  CLI::App app{
      "Listen on a MAVLink link for a while and tell what arrives: each sender's messages, their "
      "counts and rates, and the link's errors. Sends nothing."};
  LinkOptions options;
  double seconds = 5;
  bool json = false, passphrase = false;
  app.add_option("--bind", options.bind, "UDP address to listen on, host:port (default 127.0.0.1:14540)")
      ->check([](const std::string& text) {
        return parse_endpoint(text) ? std::string() : "not an IPv4 host:port: '" + text + "'";
      });
  app.add_option("--serial", options.serial, "a serial device instead of UDP, e.g. /dev/ttyAMA0");
  app.add_option("--baud", options.baud, "the serial line's rate (default 57600)");
  app.add_option("--seconds", seconds, "how long to listen (default 5)")
      ->check(alight::within(alight::Bounds::above(0, alight::kMaxSeconds)));
  app.add_flag("--json", json, "one JSON object on stdout instead of a table");
  app.add_flag("--key-from-passphrase", passphrase,
               "listen to nothing: print the signing key (64 hex digits, for signing_key_file) that "
               "MAVProxy, QGroundControl and Mission Planner make of the passphrase on the first "
               "line of standard input: its SHA-256");
  app.footer("Exit codes: 0 listened, 1 the link could not be opened, 2 usage.");
  if (auto code = alight::parse_arguments(app, argc, argv)) return *code;
  if (passphrase) return key_from_passphrase_main();

  std::string error;
  const std::unique_ptr<Transport> link = open_link(options, error);
  if (!link) {
    std::fprintf(stderr, "alight mavlink: %s\n", error.c_str());
    return kExitBadInput;
  }
  const std::string where = options.serial.empty() ? options.bind : options.serial;
  std::fprintf(stderr, "alight mavlink: listening on %s for %g s\n", where.c_str(), seconds);
  // Every message of the common dialect (the published definitions, generated at build time).
  const Registry known = common_dialect_registry();
  Parser parser(known, link->framing());
  Frame frame;
  std::map<std::tuple<int, int, uint32_t>, Seen> seen;  // (system, component, message)
  std::array<uint8_t, 65536> buffer;
  const int64_t start = monotonic_ns(), end = start + static_cast<int64_t>(seconds * 1e9);
  while (monotonic_ns() < end) {
    int64_t arrival = 0;
    const long n = link->receive(buffer, error, arrival);
    if (n < 0) {
      std::fprintf(stderr, "alight mavlink: %s\n", error.c_str());
      return kExitBadInput;
    }
    if (n == 0) {
      usleep(1000);
      continue;
    }
    parser.feed(std::span<const uint8_t>(buffer.data(), static_cast<size_t>(n)));
    while (parser.next(frame)) {
      Seen& s = seen[{frame.system, frame.component, frame.id}];
      if (s.count++ == 0) s.first_ns = arrival;
      s.last_ns = arrival;
    }
  }

  const Parser::Counts& c = parser.counts();
  const auto rate = [](const Seen& s) {
    return s.count > 1 && s.last_ns > s.first_ns ? (s.count - 1) / (1e-9 * static_cast<double>(s.last_ns - s.first_ns)) : 0.0;
  };
  // Messages not in the dialect (unchecked: whole-looking frames of unknown ids) by number.
  for (const Parser::UnknownFrames& u : parser.unknown_frames())
    seen[{u.system, u.component, u.id}].count += u.count;
  const auto name = [&](uint32_t id) {
    const Registry::Known* k = known.find(id);
    return k ? std::string(k->definition.name) : std::to_string(id);
  };
  const auto checked = [&](uint32_t id) { return known.find(id) != nullptr; };
  if (json) {
    std::printf("{\"seconds\":%g,\"frames\":%llu,\"crc_errors\":%llu,\"unknown\":%llu,"
                "\"lost\":%llu,\"truncated\":%llu,\"skipped_bytes\":%llu,\"messages\":[",
                seconds, static_cast<unsigned long long>(c.frames),
                static_cast<unsigned long long>(c.crc_errors),
                static_cast<unsigned long long>(c.unknown), static_cast<unsigned long long>(c.lost),
                static_cast<unsigned long long>(c.truncated), static_cast<unsigned long long>(c.skipped_bytes));
    bool first = true;
    for (const auto& [key, s] : seen) {
      const auto& [system, component, id] = key;
      std::printf("%s{\"system\":%d,\"component\":%d,\"id\":%u,\"name\":\"%s\",\"count\":%llu,"
                  "\"rate_hz\":%.3f,\"checked\":%s}",
                  first ? "" : ",", system, component, id, name(id).c_str(),
                  static_cast<unsigned long long>(s.count), rate(s), checked(id) ? "true" : "false");
      first = false;
    }
    std::printf("]}\n");
    return kExitOk;
  }
  std::printf("listened %.1f s on %s: %llu frames, %llu checksum errors, %llu lost (sequence gaps), "
              "%llu start markers of messages not known here\n",
              seconds, where.c_str(),
              static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.crc_errors),
              static_cast<unsigned long long>(c.lost), static_cast<unsigned long long>(c.unknown));
  if (seen.empty()) {
    std::printf("no MAVLink frame arrived\n");
    return kExitOk;
  }
  std::printf("%6s %9s  %-20s %8s %9s\n", "system", "component", "message", "count", "rate/Hz");
  for (const auto& [key, s] : seen) {
    const auto& [system, component, id] = key;
    std::printf("%6d %9d  %-20s %8llu %9.1f%s\n", system, component, name(id).c_str(),
                static_cast<unsigned long long>(s.count), rate(s),
                checked(id) ? "" : "  (not in the common dialect: checksum not checked)");
  }
  return kExitOk;
}

}  // namespace mavlink

ALIGHT_PLUGIN("mavlink_inspect", "1.0")
ALIGHT_PLUGIN_COMMANDS(ALIGHT_COMMAND("mavlink",
                                      "listen on a MAVLink link and tell what arrives (the "
                                      "autopilot's wiring, before flying on it)",
                                      &mavlink::inspect_main))
