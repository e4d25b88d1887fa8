#!/usr/bin/env bash
# Every benchmark of docs/performance.md in one run, compared cases interleaved (A B A B ...) so
# that the noise of a shared machine falls on all of them alike. Builds in Release first if
# needed (bench/lib.sh). Prints a report (medians over repetitions, p99, ratios, targets) and
# leaves it, with every raw summary line, in the output directory.
#
#   bench/run.sh
#   env: BENCH_REPS (3)              repetitions of every compared case
#        BENCH_DOMAIN (202)          DDS domain of the ping-pong (the soak uses 201)
#        PINGPONG_COUNT (20000)      measured round trips per repetition
#        PINGPONG_WARMUP (1000)      round trips ignored first (discovery, caches)
#        PINGPONG_RATE (1000)        pings per second
#        PINGPONG_CASES              default "plexus raw_udp raw_default raw_udp_thread
#                                    raw_udp_thread_pub" (the last two: raw Fast DDS with the
#                                    executor's thread structure, to explain plexus vs raw_udp)
#        JITTER_DURATION (20)        seconds per jitter repetition
#        JITTER_FIFO (0)             1: also both jitter loops at SCHED_FIFO 80 (needs root)
#        SIM_DURATION (600)          simulated seconds of the closed loop
#        BENCH_OUT                   output directory (default: a new /tmp/plexus_bench.*)
#
# Items: (a) in-process hop and (d) executor step overhead: Google Benchmark over the executor
# API (bench/micro/executor_bench.cpp). The cost of one control step, std/FractionalPi's
# discretisations against std/Pid's law (control_bench, bench/micro/fractional_pi_bench.cpp). The
# pneumatic hand's estimation and control per 100 Hz cycle (hand_cycle_bench,
# bench/micro/hand_cycle_bench.cpp). (b) DDS ping-pong between two `plexus` processes,
# (c) raw Fast DDS with Plexus' QoS and UDPv4 only, (c') the same with default transports
# (bench/raw/raw_pingpong.cpp). (e) simulated-time speed of configs/examples/closed_loop.xml,
# with and without its recorder. (g) the PneuNet campaign, Table III's 1050 trials with 1 and 2
# workers (bench/pneunet_campaign.sh). (f) period jitter of a 1 kHz component against a bare
# clock_nanosleep loop (bench/raw/bare_loop.cpp). And the floor of one thread wake-up through an
# eventfd (bench/raw/wake_latency.cpp), which explains (b) against (c).
set -euo pipefail
source "$(dirname "$0")/lib.sh"

reps="${BENCH_REPS:-3}"
domain="${BENCH_DOMAIN:-202}"
count="${PINGPONG_COUNT:-20000}"
warmup="${PINGPONG_WARMUP:-1000}"
rate="${PINGPONG_RATE:-1000}"
cases="${PINGPONG_CASES:-plexus raw_udp raw_default raw_udp_thread raw_udp_thread_pub}"
jitter_duration="${JITTER_DURATION:-20}"
sim_duration="${SIM_DURATION:-600}"
out="${BENCH_OUT:-$(mktemp -d /tmp/plexus_bench.XXXXXX)}"
mkdir -p "$out"
results="$out/results.txt"
: >"$results"

bench_ensure_build
started=$(date +%s)
bench_note_machine | tee "$out/machine.txt"
echo "bench: output in $out"

now_ns() { date +%s%N; }

# ---- (a), (d): Google Benchmark, repetitions interleaved at random ----
echo "bench: (a) in-process hop, (d) executor step overhead"
"$bench_bin/plexus_micro_bench" --benchmark_repetitions="$reps" \
  --benchmark_enable_random_interleaving=true --benchmark_min_time=0.5 \
  --benchmark_out="$out/micro.json" --benchmark_out_format=json \
  --benchmark_display_aggregates_only=true >"$out/micro.txt" 2>&1

# ---- control step: FractionalPi against Pid (ten repetitions each, set in the benchmark) ----
echo "bench: control step, std/FractionalPi's discretisations against std/Pid's law"
"$bench_bin/control_bench" --benchmark_enable_random_interleaving=true \
  --benchmark_out="$out/control.json" --benchmark_out_format=json >"$out/control.txt" 2>&1

# ---- the pneumatic hand's 100 Hz cycle: five FingerMekf, JointAngles, TrackingControl ----
echo "bench: the hand's estimation and control per 100 Hz cycle (configs/hand/closed_loop.xml)"
"$bench_bin/hand_cycle_bench" --benchmark_repetitions="$reps" \
  --benchmark_out="$out/hand.json" --benchmark_out_format=json >"$out/hand.txt" 2>&1

# ---- (b), (c), (c'): ping-pong, cases interleaved ----
# Both sides ignore the first $warmup pongs, whenever discovery lets them come, and measure the
# next $count. The raw ping waits for matching before it starts; a Plexus component cannot see
# DDS matching, so the Plexus ping sends 3 s worth of extra pings to cover discovery. The ping
# process runs until its pings had time to come back; the echo process until told to stop.
plexus_pings=$((count + warmup + 3 * rate))
ping_seconds=$(python3 -c "print($plexus_pings / $rate + 1.0)")
echo_seconds=$(python3 -c "print(int($ping_seconds) + 30)")
run_pingpong() {
  local case="$1" rep="$2" echo_pid rc=0
  local log="$out/pingpong_${case}_$rep"
  if [[ "$case" == plexus ]]; then
    "$plexus_bin" run "$bench_root/bench/configs/pingpong_echo.xml" --domain "$domain" \
      --duration "$echo_seconds" --output-dir "$out" >"$log.echo.log" 2>&1 &
    echo_pid=$!
    sleep 1
    "$plexus_bin" run "$bench_root/bench/configs/pingpong_ping.xml" --domain "$domain" \
      --duration "$ping_seconds" --output-dir "$out" --set "ping.count=$plexus_pings" \
      --set "stats.warmup=$warmup" --set "stats.count=$count" --set "stats.label=plexus_dds" \
      --set "stats.output=$results" \
      >"$log.ping.log" 2>&1 || rc=$?
  else
    local transport hop
    case "$case" in
      raw_udp) transport=udp hop=listener ;;
      raw_default) transport=default hop=listener ;;
      raw_udp_thread) transport=udp hop=thread ;;
      raw_udp_thread_pub) transport=udp hop=thread_pub ;;
      *) echo "bench: unknown ping-pong case $case" >&2; return 1 ;;
    esac
    "$bench_bin/raw_pingpong" --role echo --domain "$domain" --transport "$transport" \
      --hop "$hop" --duration "$echo_seconds" >"$log.echo.log" 2>&1 &
    echo_pid=$!
    sleep 1
    "$bench_bin/raw_pingpong" --role ping --domain "$domain" --transport "$transport" \
      --hop "$hop" --rate "$rate" --count "$count" --warmup "$warmup" --label "$case" \
      --output "$results" >"$log.ping.log" 2>&1 || rc=$?
  fi
  kill -INT "$echo_pid" 2>/dev/null || true
  wait "$echo_pid" || true
  echo "run pingpong case=$case rep=$rep exit=$rc" >>"$results"
}
for ((rep = 1; rep <= reps; ++rep)); do
  for case in $cases; do
    echo "bench: (b/c) ping-pong $case, repetition $rep of $reps"
    run_pingpong "$case" "$rep"
  done
done

# ---- the floor of one thread hop, to explain (b) against (c) ----
echo "bench: thread wake-up floor (eventfd + epoll)"
for cpus in split same any; do
  "$bench_bin/wake_latency" --count 5000 --cpus "$cpus" --output "$results"
done

# ---- (e): simulated-time speed ----
# The graph without its recorder, made from the example so that the two never drift apart.
sed '/<component name="recorder"/,/<\/component>/d' "$bench_root/configs/examples/closed_loop.xml" \
  >"$out/closed_loop_no_recorder.xml"
run_sim() {
  local name="$1" graph="$2" dir start end rc=0
  dir="$(mktemp -d "$out/sim.XXXXXX")"
  start=$(now_ns)
  "$plexus_bin" run "$graph" --sim --duration "$sim_duration" --no-dds --output-dir "$dir" \
    >"$dir/run.log" 2>&1 || rc=$?
  end=$(now_ns)
  echo "sim.$name wall_ns=$((end - start)) sim_s=$sim_duration exit=$rc" >>"$results"
  rm -rf "$dir"
}
echo "bench: (e) simulated-time speed"
for ((rep = 1; rep <= reps; ++rep)); do
  run_sim closed_loop "$bench_root/configs/examples/closed_loop.xml"
  run_sim no_recorder "$out/closed_loop_no_recorder.xml"
done

# ---- (g): the PneuNet campaign (Table III in simulation), 1 and 2 workers ----
BENCH_OUT="$out" BENCH_REPS="$reps" PLEXUS_BENCH_NO_BUILD=1 "$bench_root/bench/pneunet_campaign.sh"

# ---- (f): period jitter, plexus and the bare loop alternating ----
for ((rep = 1; rep <= reps; ++rep)); do
  echo "bench: (f) jitter, repetition $rep of $reps"
  "$plexus_bin" run "$bench_root/bench/configs/jitter_1khz.xml" --duration "$jitter_duration" \
    --no-dds --output-dir "$out" --set "probe.output=$results" >"$out/jitter_plexus_$rep.log" 2>&1
  "$bench_bin/bare_loop" --rate 1000 --duration "$jitter_duration" --output "$results"
  if [[ "${JITTER_FIFO:-0}" == 1 ]]; then
    "$plexus_bin" run "$bench_root/bench/configs/jitter_1khz_fifo.xml" --duration "$jitter_duration" \
      --no-dds --output-dir "$out" --set "probe.output=$results" >"$out/jitter_fifo_$rep.log" 2>&1
    chrt -f 80 "$bench_bin/bare_loop" --rate 1000 --duration "$jitter_duration" \
      --label bare_1khz_fifo --output "$results"
  fi
done

echo "bench: finished in $(($(date +%s) - started)) s"
python3 "$bench_root/bench/summarize.py" "$out" | tee "$out/report.md"
