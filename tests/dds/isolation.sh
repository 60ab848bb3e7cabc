#!/usr/bin/env bash
# DDS taps isolation (docs/performance.md, "DDS taps"): the same realtime graph (a 1 kHz
# counter with a 1 ms deadline, tapped whole) run side by side without DDS, with DDS and
# no subscriber, with three subscribers, and with two subscribers stopped (SIGSTOP) while
# matched. Prints the counter's run-time percentiles, deadline misses and tap drops.
# Usage: tests/dds/isolation.sh [SECONDS]   (loopback only; domain 150)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
B=build/release/bin
S=${1:-10}
D=150
dir=$(mktemp -d)
cat > "$dir/g.xml" <<XML
<graph name="isolation" clock="realtime" dds_domain="$D">
  <plugin_dir path="$PWD/build/release/tests/plugins"/>
  <stage name="a" type="testkit.counter" rate_hz="1000" deadline_ms="1"/>
  <stage name="sink" type="testkit.sink" trigger="in"/>
  <connect from="a.out" to="sink.in" queue="16"/>
  <tap port="a.out" topic="rt/bench/count"/>
  <tap port="a.out" topic="rt/bench/count_50hz" rate_hz="50"/>
</graph>
XML
run() { $B/alight run "$dir/g.xml" --duration "$S" -q --report "$dir/$1.json" "${@:2}"; }
run off --dds off
run alone
$B/alight-ground --domain $D echo rt/bench/count --json > /dev/null & e=$!
$B/alight-ground --domain $D stats --interval 0 > /dev/null & s=$!
$B/alight-ground --domain $D record "$dir/r.mcap" > /dev/null 2>&1 & r=$!
sleep 1.5
run three
kill -INT $r; wait $r || true
(sleep 2; kill -STOP $e $s) &
run stalled
kill -CONT $e $s; kill $e $s; wait $e $s 2>/dev/null || true
/usr/bin/python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
print(f"{'case':10} {'runs':>6} {'p50/us':>7} {'p90':>7} {'p99':>7} {'p99.9':>7} {'max':>8} {'jit p99':>8} {'misses':>6} {'published':>9} {'dropped':>7}")
for case in ["off", "alone", "three", "stalled"]:
    r = json.load(open(f"{d}/{case}.json"))
    a = next(s for s in r["stages"] if s["name"] == "a")
    e, j = a["exec_us"], a["jitter_us"]
    taps = r.get("dds", {}).get("taps", [{}])
    pub = taps[0].get("published", "-") if taps else "-"
    drop = taps[0].get("dropped", "-") if taps else "-"
    print(f"{case:10} {a['runs']:>6} {e['p50']:>7} {e['p90']:>7} {e['p99']:>7} {e['p999']:>7} {e['max']:>8} {j['p99']:>8} {a['deadline_misses']:>6} {pub:>9} {drop:>7}")
PY
rm -rf "$dir"
