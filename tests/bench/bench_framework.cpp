// What the runtime costs: a message hop through a chain of stages in `sim`,
// side by side with a direct function-call chain doing the same work; a hop
// across threads in `realtime`; periodic release jitter, side by side with a
// bare clock_nanosleep loop. docs/performance.md quotes and explains the numbers.
//
//   build/release/bin/bench_framework --benchmark_min_time=0.05

#include <alight/runtime.hpp>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

alight::LoadOptions options() {
  alight::LoadOptions o;
  o.plugin_dirs = {ALIGHT_TEST_PLUGIN_DIR};
  o.default_plugin_dirs = false;
  return o;
}

std::unique_ptr<alight::Graph> load(const std::string& xml) {
  std::vector<alight::Problem> problems;
  auto g = alight::Graph::load_string(xml, "/tmp/bench.xml", options(), problems);
  if (!g) {
    for (auto& p : problems) fprintf(stderr, "%s\n", p.str().c_str());
    std::abort();
  }
  return g;
}

/// counter → relay × hops → sink, all on one thread; `queue` connections.
std::string chain_xml(int hops, const std::string& extra_threads = "", bool alternate = false) {
  std::string xml = "<graph>" + extra_threads +
                    R"(<stage name="c" type="testkit.counter" rate_hz="1000")" +
                    (alternate ? R"( thread="a")" : "") + "/>";
  std::string prev = "c";
  for (int i = 0; i < hops; ++i) {
    std::string name = "r" + std::to_string(i);
    xml += R"(<stage name=")" + name + R"(" type="testkit.relay" trigger="in")" +
           (alternate ? std::string(R"( thread=")") + (i % 2 ? "a" : "b") + "\"" : std::string()) +
           "/>";
    xml += R"(<connect from=")" + prev + R"(.out" to=")" + name + R"(.in" queue="64"/>)";
    prev = name;
  }
  xml += R"(<stage name="s" type="testkit.sink" trigger="in"/><connect from=")" + prev +
         R"(.out" to="s.in" queue="64"/>)";
  if (hops > 0) xml += R"(<path name="hop" from="c" to="r0"/>)";
  return xml + "</graph>";
}

constexpr double kSimSeconds = 20.0;  // 20 000 messages from the 1 kHz counter

// ---- In-thread hops (sim) -------------------------------------------------------------

void BM_SimChain(benchmark::State& state) {
  const int hops = static_cast<int>(state.range(0));
  const std::string xml = chain_xml(hops);
  for (auto _ : state) {
    state.PauseTiming();
    auto g = load(xml);
    state.ResumeTiming();
    g->run({.duration_s = kSimSeconds, .print_summary = false, .handle_signals = false});
  }
  const double messages = kSimSeconds * 1000;
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * messages));
  state.counters["ns_per_message"] = benchmark::Counter(
      messages, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SimChain)->Arg(0)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

// The same work without the runtime: a message struct copied and incremented
// through a chain of virtual calls, one per hop.
struct Count {
  uint64_t header[8];
  uint64_t n;
  double payload[4];
};
struct Hop {
  virtual ~Hop() = default;
  virtual void take(const Count& c) = 0;
};
struct RelayHop final : Hop {
  Hop* next = nullptr;
  void take(const Count& c) override {
    Count copy = c;
    copy.n += 1;
    next->take(copy);
  }
};
struct SinkHop final : Hop {
  uint64_t received = 0, last = 0;
  void take(const Count& c) override {
    last = c.n;
    ++received;
  }
};

void BM_DirectChain(benchmark::State& state) {
  const int hops = static_cast<int>(state.range(0));
  std::vector<RelayHop> relays(hops);
  SinkHop sink;
  for (int i = 0; i < hops; ++i)
    relays[i].next = i + 1 < hops ? static_cast<Hop*>(&relays[i + 1]) : &sink;
  Hop* first = hops ? static_cast<Hop*>(&relays[0]) : &sink;
  const int messages = static_cast<int>(kSimSeconds * 1000);
  for (auto _ : state) {
    for (int m = 0; m < messages; ++m) {
      Count c{};
      c.n = static_cast<uint64_t>(m);
      first->take(c);
    }
    benchmark::DoNotOptimize(sink.last);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * messages));
  state.counters["ns_per_message"] = benchmark::Counter(
      messages, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DirectChain)->Arg(0)->Arg(1)->Arg(4)->Arg(16);

// ---- Cross-thread hop (realtime) --------------------------------------------------------

void report_latency(benchmark::State& state, const nlohmann::json& path) {
  state.counters["hops"] = path["count"].get<double>();
  state.counters["p50_us"] = path["latency_ms"]["p50"].get<double>() * 1000;
  state.counters["p99_us"] = path["latency_ms"]["p99"].get<double>() * 1000;
  state.counters["max_us"] = path["latency_ms"]["max"].get<double>() * 1000;
}

/// A 1 kHz counter stamping each message with the clock as it sends, and one
/// relay: the path latency from that stamp to the relay's completion is one hop
/// (the hand-over, the wake-up of the relay's thread, and the relay's short run).
void BM_RealtimeHop(benchmark::State& state) {
  const bool cross = state.range(0) != 0;
  const int spin_us = static_cast<int>(state.range(1));
  const std::string threads =
      R"(<thread name="a"/><thread name="b" spin_us=")" + std::to_string(spin_us) + R"("/>)";
  std::string xml = std::string("<graph>") + threads + R"(
    <stage name="c" type="testkit.counter" rate_hz="1000" thread="a"><param name="stamp_now" value="true"/></stage>
    <stage name="r0" type="testkit.relay" trigger="in" thread=")" +
                    (cross ? "b" : "a") + R"("/>
    <stage name="s" type="testkit.sink" trigger="in" thread="a"/>
    <connect from="c.out" to="r0.in" queue="64"/>
    <connect from="r0.out" to="s.in" queue="64"/>
    <path name="hop" from="c" to="r0"/></graph>)";
  nlohmann::json report;
  for (auto _ : state) {
    auto g = load(xml);
    auto r = g->run({.clock = alight::ClockKind::kRealtime,
                     .duration_s = 3.0,
                     .print_summary = false,
                     .handle_signals = false});
    report = nlohmann::json::parse(r.report_json);
  }
  report_latency(state, report["paths"][0]);
}
BENCHMARK(BM_RealtimeHop)
    ->ArgNames({"cross_thread", "spin_us"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1100})  // the reader polls ≥ one period: it never sleeps
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// ---- Release jitter ---------------------------------------------------------------------

void BM_ReleaseJitterAlight(benchmark::State& state) {
  nlohmann::json report;
  for (auto _ : state) {
    auto g = load(R"(<graph><stage name="c" type="testkit.counter" rate_hz="1000"/></graph>)");
    auto r = g->run({.clock = alight::ClockKind::kRealtime,
                     .duration_s = 3.0,
                     .print_summary = false,
                     .handle_signals = false});
    report = nlohmann::json::parse(r.report_json);
  }
  const auto& j = report["stages"][0]["jitter_us"];
  state.counters["releases"] = report["stages"][0]["runs"].get<double>();
  state.counters["p50_us"] = j["p50"].get<double>();
  state.counters["p99_us"] = j["p99"].get<double>();
  state.counters["max_us"] = j["max"].get<double>();
}
BENCHMARK(BM_ReleaseJitterAlight)->Iterations(1)->Unit(benchmark::kSecond);

int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

/// The floor: the same 1 kHz release with nothing but clock_nanosleep(TIMER_ABSTIME).
void BM_ReleaseJitterBareSleep(benchmark::State& state) {
  std::vector<int64_t> jitter;
  for (auto _ : state) {
    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
    jitter.clear();
    const int64_t t0 = monotonic_ns() + 20'000'000;
    for (int k = 0; k < 3000; ++k) {
      const int64_t release = t0 + k * 1'000'000LL;
      timespec ts{static_cast<time_t>(release / 1'000'000'000),
                  static_cast<long>(release % 1'000'000'000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      jitter.push_back(monotonic_ns() - release);
    }
  }
  std::sort(jitter.begin(), jitter.end());
  auto q = [&](double p) {
    return jitter[std::min(jitter.size() - 1, static_cast<size_t>(p * jitter.size()))] * 1e-3;
  };
  state.counters["releases"] = static_cast<double>(jitter.size());
  state.counters["p50_us"] = q(0.5);
  state.counters["p99_us"] = q(0.99);
  state.counters["max_us"] = jitter.back() * 1e-3;
}
BENCHMARK(BM_ReleaseJitterBareSleep)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
