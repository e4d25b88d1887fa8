#!/usr/bin/env bash
# Issue 16's numbers across machines (docs/deployment.md, "What was measured"), in one run on a
# LAN of network namespaces (tests/support/netns-lan.sh):
#
# 1. The DDS ping-pong of docs/performance.md (b) and (c) on three paths, interleaved
#    (a b c a b c ...) so that the noise of a shared machine falls on all alike:
#      plexus_veth  two `plexus run` processes on two machines, over the veths and the bridge
#      plexus_lo    the same two processes on one machine (its loopback)
#      raw_veth     raw_pingpong (raw Fast DDS, Plexus' QoS, UDPv4) over the same veths
#    each in three modes: "latency" (1 kHz, reliable), "best_effort" and "reliable" (FLOOD_RATE
#    pings per second). One-way = round trip / 2; the flood modes give the rate delivered both
#    ways at that offered rate. Medians of RUNS repetitions; the ratios plexus_veth / plexus_lo
#    and plexus_veth / raw_veth.
# 2. The time from `plexus launch SYSTEM` to every topic between its three processes (sensor ->
#    controller -> actuator) matched on both sides, as their debug log lines say ("matched a
#    reader", "matched a writer of plexus/..."): on one machine (one launch), and on three
#    machines (one launch per machine with --machine, started together, timed from the first).
#    Median of LAUNCH_RUNS.
#
#   bench/netns_latency.sh [BUILD_DIR]      (root; default BUILD_DIR: build)
#   env: RUNS (3), COUNT (5000) measured round trips at 1 kHz after WARMUP (500) ignored ones,
#        FLOOD_RATE (10000), FLOOD_SECONDS (2) measured per flood after a second ignored,
#        LAUNCH_RUNS (5), OUT (a directory to keep the raw summary lines in, results.txt)
# The Plexus ping cannot see DDS matching, so it sends 3 s of extra pings and the first WARMUP
# pongs are ignored (as bench/run.sh); raw_pingpong waits for matching. Messages are 64 bytes
# (bench/idl/bench.idl's Sample64, the only benchmark type): larger payloads are not measured.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
plexus=$build/bin/plexus
raw=$build/bench/raw_pingpong
lan_script=$root/tests/support/netns-lan.sh
runs=${RUNS:-3}
latency_count=${COUNT:-5000}
latency_warmup=${WARMUP:-500}
flood_rate=${FLOOD_RATE:-10000}
flood_seconds=${FLOOD_SECONDS:-2}
launch_runs=${LAUNCH_RUNS:-5}
domain=197  # its own (a test uses 196); inside the namespaces anyway
prefix=plxlat$$
work=$(mktemp -d)
mkdir -p "${OUT:-$work}"
results=${OUT:-$work}/results.txt
: >"$results"
trap '"$lan_script" down $prefix; rm -rf "$work"' EXIT
for binary in "$plexus" "$raw"; do
  [[ -x $binary ]] || {
    echo "netns_latency: missing $binary (build plexus_cli plexus_std plexus_bench raw_pingpong)" >&2
    exit 1
  }
done
"$lan_script" up $prefix 3
h0=(ip netns exec $prefix-h0)
h1=(ip netns exec $prefix-h1)

# ---- 1. ping-pong ----
# pingpong PATH MODE: one repetition; appends <PATH>_<MODE>.rtt/.a_to_b/.b_to_a lines.
pingpong() {
  local path=$1 mode=$2 rate=$flood_rate reliability=reliable
  # A flood is measured for FLOOD_SECONDS after a second of warm-up, past discovery's transient.
  local count=$((flood_seconds * flood_rate)) warmup=$flood_rate
  [[ $mode == latency ]] && rate=1000 count=$latency_count warmup=$latency_warmup
  [[ $mode == best_effort ]] && reliability=best_effort
  local label=${path}_$mode echo_ns=("${h1[@]}")
  [[ $path == plexus_lo ]] && echo_ns=("${h0[@]}")
  local pings=$((count + warmup + 3 * rate))
  local ping_seconds=$((pings / rate + 1)) echo_pid
  if [[ $path == raw_veth ]]; then
    "${echo_ns[@]}" "$raw" --role echo --domain $domain --reliability $reliability \
      --duration $((ping_seconds + 30)) >>"$work/$label.log" 2>&1 &
    echo_pid=$!
    "${h0[@]}" "$raw" --role ping --domain $domain --reliability $reliability --rate $rate \
      --count "$count" --warmup "$warmup" --label "$label" --output "$results" \
      >>"$work/$label.log" 2>&1 || echo "netns_latency: $label failed (log $work/$label.log)" >&2
  else
    for side in ping echo; do
      sed -e "s/reliability=\"reliable\"/reliability=\"$reliability\"/" \
        -e "s/rate=\"1000\"/rate=\"$rate\"/" "$root/bench/configs/pingpong_$side.xml" \
        >"$work/$label.$side.xml"
    done
    "${echo_ns[@]}" "$plexus" run "$work/$label.echo.xml" --domain $domain \
      --duration $((ping_seconds + 30)) --output-dir "$work" >>"$work/$label.log" 2>&1 &
    echo_pid=$!
    "${h0[@]}" "$plexus" run "$work/$label.ping.xml" --domain $domain --duration $ping_seconds \
      --output-dir "$work" --set "ping.count=$pings" --set "stats.warmup=$warmup" \
      --set "stats.count=$count" --set "stats.label=$label" --set "stats.output=$results" \
      >>"$work/$label.log" 2>&1 || echo "netns_latency: $label failed (log $work/$label.log)" >&2
  fi
  kill -INT $echo_pid 2>/dev/null || true
  wait $echo_pid || true
}

for ((rep = 1; rep <= runs; rep++)); do
  for mode in latency best_effort reliable; do
    for path in plexus_veth plexus_lo raw_veth; do
      echo "netns_latency: $path $mode, repetition $rep of $runs" >&2
      pingpong $path $mode
    done
  done
done

# ---- 2. launch to matched ----
cat >"$work/sensor.xml" <<XML
<graph name="sensor">
  <component name="sensor" type="std/SignalSource" rate="100">
    <output port="y" topic="measurement"/>
  </component>
</graph>
XML
cat >"$work/controller.xml" <<XML
<graph name="controller">
  <component name="controller" type="std/Gain">
    <input port="u" topic="measurement"/>
    <output port="y" topic="command"/>
  </component>
</graph>
XML
cat >"$work/actuator.xml" <<XML
<graph name="actuator">
  <topic name="applied" export="false"/>
  <component name="actuator" type="std/Gain">
    <input port="u" topic="command"/>
    <output port="y" topic="applied"/>
  </component>
</graph>
XML
system() {  # system FILE MACHINES_XML: the three processes, on the machines given (or none)
  cat >"$1" <<XML
<system name="chain" domain="$domain">
  $2
  <process name="sensor" graph="sensor.xml" ${3:-}/>
  <process name="controller" graph="controller.xml" ${4:-}/>
  <process name="actuator" graph="actuator.xml" ${5:-}/>
</system>
XML
}
system "$work/one.system.xml" ""
system "$work/three.system.xml" \
  '<machine name="m0" address="10.200.0.1"/><machine name="m1" address="10.200.0.2"/><machine name="m2" address="10.200.0.3"/>' \
  'machine="m0"' 'machine="m1"' 'machine="m2"'
"$plexus" check "$work/three.system.xml" >/dev/null

# The four halves of the two matches, as the launches' prefixed debug lines say them.
expected=(
  '^sensor +\| .*"measurement": matched a reader'
  '^controller +\| .*"measurement": matched a writer of plexus/sensor '
  '^controller +\| .*"command": matched a reader'
  '^actuator +\| .*"command": matched a writer of plexus/controller '
)
# launch_to_matched LAYOUT: ms from the (first) launch's exec to the last of the four lines.
launch_to_matched() {
  local layout=$1 fifo=$work/launch.fifo pids=() start line seen=() end=""
  rm -f "$fifo" && mkfifo "$fifo"
  exec 3<>"$fifo"
  start=$(date +%s%N)
  if [[ $layout == one ]]; then
    PLEXUS_LOG_LEVEL=debug "${h0[@]}" "$plexus" launch "$work/one.system.xml" >&3 2>/dev/null &
    pids+=($!)
  else
    local i
    for i in 0 1 2; do
      PLEXUS_LOG_LEVEL=debug ip netns exec $prefix-h$i "$plexus" launch "$work/three.system.xml" \
        --machine m$i >&3 2>/dev/null &
      pids+=($!)
    done
  fi
  local deadline=$((start + 20000000000))
  while (($(date +%s%N) < deadline)); do
    IFS= read -r -t 1 line <&3 || continue
    local k
    for k in "${!expected[@]}"; do
      [[ -z ${seen[$k]:-} && $line =~ ${expected[$k]} ]] && seen[$k]=$(date +%s%N)
    done
    if ((${#seen[@]} == ${#expected[@]})); then
      end=$(printf '%s\n' "${seen[@]}" | sort -n | tail -1)
      break
    fi
  done
  kill -INT "${pids[@]}" 2>/dev/null || true
  # Drain the pipe while the launches stop, so that none blocks writing its last lines.
  while kill -0 "${pids[@]}" 2>/dev/null; do read -r -t 0.2 line <&3 || true; done
  wait "${pids[@]}" 2>/dev/null || true
  exec 3<&-
  if [[ -n $end ]]; then
    echo "launch.$layout matched_ms=$(((end - start) / 1000000))" >>"$results"
  else
    echo "launch.$layout matched_ms=- (not all matched in 20 s)" >>"$results"
  fi
}
for ((rep = 1; rep <= launch_runs; rep++)); do
  for layout in one three; do
    echo "netns_latency: launch to matched, $layout machine(s), run $rep of $launch_runs" >&2
    launch_to_matched $layout
  done
done

python3 - "$results" "$flood_rate" <<'PY'
import re, statistics, sys
results, flood_rate = sys.argv[1], int(sys.argv[2])
runs = {}
launch = {}
for line in open(results):
    words = line.split()
    fields = dict(w.split("=", 1) for w in words[1:] if "=" in w)
    if words[0].endswith(".rtt"):
        runs.setdefault(words[0][:-4], []).append(fields)
    elif words[0].startswith("launch."):
        launch.setdefault(words[0][7:], []).append(fields["matched_ms"])
med = lambda xs: statistics.median(xs) if xs else float("nan")
def one_way(label, key):  # median over repetitions of RTT/2 in us
    return med([int(f[key]) / 2000 for f in runs.get(label, []) if int(f["count"]) > 0])
def delivered(label):  # pongs per second over the measured span, median over repetitions
    return med([int(f["count"]) / (int(f["span_ns"]) / 1e9)
                for f in runs.get(label, []) if int(f["span_ns"]) > 0])
def lost(label):  # percent of the measured span's pings whose pong never came
    return med([100 * int(f["lost"]) / (int(f["count"]) + int(f["lost"]))
                for f in runs.get(label, []) if int(f["count"]) > 0])
paths = ["plexus_veth", "plexus_lo", "raw_veth"]
print("| mode | path | one-way p50 us | p90 us | p99 us | delivered samples/s | MB/s each way | lost % | reps |")
print("|---|---|---|---|---|---|---|---|---|")
for mode in ["latency", "best_effort", "reliable"]:
    rate = 1000 if mode == "latency" else flood_rate
    for path in paths:
        label = f"{path}_{mode}"
        d = delivered(label)
        print(f"| {mode} ({rate}/s offered) | {path} | {one_way(label, 'p50_ns'):.1f} | "
              f"{one_way(label, 'p90_ns'):.1f} | {one_way(label, 'p99_ns'):.1f} | {d:.0f} | "
              f"{d * 64 / 1e6:.3f} | {lost(label):.2f} | {len(runs.get(label, []))} |")
print()
print("| mode | ratio | p50 | p99 | delivered |")
print("|---|---|---|---|---|")
for mode in ["latency", "best_effort", "reliable"]:
    for other in ["plexus_lo", "raw_veth"]:
        a, b = f"plexus_veth_{mode}", f"{other}_{mode}"
        print(f"| {mode} | plexus_veth / {other} | {one_way(a, 'p50_ns') / one_way(b, 'p50_ns'):.2f} | "
              f"{one_way(a, 'p99_ns') / one_way(b, 'p99_ns'):.2f} | "
              f"{delivered(a) / delivered(b):.3f} |")
print()
print("| launch to all matched | median ms | runs (ms) |")
print("|---|---|---|")
for layout, values in launch.items():
    numbers = [int(v) for v in values if v != "-"]
    print(f"| {layout} machine(s) | {med(numbers):.0f} | {' '.join(values)} |")
PY
