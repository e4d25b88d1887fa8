#!/usr/bin/env bash
# Losing and regaining a host, and lossy links, across machines that are network namespaces of one
# LAN (tests/support/netns-lan.sh); docs/deployment.md, "Losing and regaining a host" and "Lossy
# links". Needs root, iproute2 and nftables, and a build with the bench plugin (plexus_bench).
#
# (1) Notice and resume: tests/cli/links_test.cpp's two scenarios, RUNS times (default 5), which
#     print their times: a sensor host (machine 0) whose "measurement" (liveliness_ms 200,
#     participant lease 1 s) two Pids require, on a controller host (machine 1) and a monitor
#     host (machine 2).
#     - kill -9 the sensor: the time until both readers have said their Pid is held (the later
#       of the two); then start it again: the time until both have said it resumed;
#     - cut its link (nftables drops everything on its eth0, both ways) until the readers'
#       participant lease has dropped it: the same two times, from the cut and from the
#       restoration.
# (2) Loss: the DDS ping-pong of bench/run.sh (bench/Ping on machine 0, bench/Echo on machine 1)
#     with N % of the packets on machine 0's eth0 dropped each way (nftables numgen), N in LOSSES
#     (default "0 1 5 20"), for a reliable topic (depth 100) and a best-effort one:
#     - latency: 1 kHz pings, PINGS of them (default 5000) after 500 of warm-up; the one-way
#       ping latency p50 / p99 (CLOCK_MONOTONIC, which the namespaces share) and the pings whose
#       pong never came back;
#     - throughput: pings offered at FLOOD_RATE (default 20000/s) for 5 s; the pongs that came
#       back per second once both sides had matched (each pong is a sample both ways).
#     The loss starts once both sides have matched: endpoint discovery through a lossy link took
#     seconds (its own heartbeats are Fast DDS' 3 s).
#   bench/netns_links.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
plexus=$build/bin/plexus
lan_script=$root/tests/support/netns-lan.sh
runs=${RUNS:-5}
losses=${LOSSES:-0 1 5 20}
pings=${PINGS:-5000}
flood_rate=${FLOOD_RATE:-20000}
domain=203
prefix=plxlinks$$
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
  "$lan_script" down $prefix
  rm -rf "$work"
}
trap cleanup EXIT

now_ms() { echo $(($(date +%s%N) / 1000000)); }
median() { sort -n | awk '{a[NR]=$1} END {if (NR) print a[int((NR+1)/2)]; else print "-"}'; }

# wait_count FILE TEXT COUNT: waits (10 s at most) until TEXT appears COUNT times in FILE.
wait_count() {
  local deadline=$(($(now_ms) + 10000))
  while (($(grep -cF -- "$2" "$1" || true) < $3)); do
    (($(now_ms) < deadline)) || return 1
    sleep 0.01
  done
}

# nft_loss PERCENT: that share of machine 0's packets dropped each way on its eth0 (100: all).
nft_loss() {
  local drop="numgen random mod 100 < $1 drop"
  if (($1 >= 100)); then drop=drop; fi
  ip netns exec $prefix-h0 nft "add table inet plexus_links; \
    add chain inet plexus_links in { type filter hook input priority 0; }; \
    add chain inet plexus_links out { type filter hook output priority 0; }; \
    add rule inet plexus_links in iifname \"eth0\" $drop; \
    add rule inet plexus_links out oifname \"eth0\" $drop"
}

# ---- (1) notice and resume: the scenarios of links_test, which times them ----
"$build/tests/cli/links_test" --gtest_filter='Links.AKilled*:Links.ACutLink*' \
  --gtest_repeat="$runs" >"$work/links_test.txt" 2>&1 || {
  cat "$work/links_test.txt" >&2
  echo "netns_links.sh: links_test failed" >&2
  exit 1
}
# times EVENT WHAT: the median of the later of the two readers' times for that event.
times() {
  grep "^$1: $2 on the controller after" "$work/links_test.txt" |
    sed -E 's/.* after ([0-9]+) ms, on the monitor after ([0-9]+) ms.*/\1 \2/' |
    awk '{print ($1 > $2 ? $1 : $2)}' | median
}
echo "| event | median ms until both other hosts held their Pid | median ms until both resumed |"
echo "|---|---|---|"
echo "| kill -9, then a restart | $(times "kill -9" held) | $(times restart resumed) |"
echo "| link cut, then restored | $(times "link cut" held) | $(times "link restored" resumed) |"
echo "($runs runs; liveliness lease 200 ms, participant lease 1 s)"
echo

# ---- (2) loss: latency and throughput ----
pingpong_graphs() {  # pingpong_graphs RELIABILITY RATE
  cat >"$work/echo.xml" <<XML
<graph name="links_echo" domain="$domain">
  <topic name="bench/ping" reliability="$1" depth="100"/>
  <topic name="bench/pong" reliability="$1" depth="100"/>
  <component name="echo" type="bench/Echo">
    <input port="in" topic="bench/ping"/>
    <output port="out" topic="bench/pong"/>
  </component>
</graph>
XML
  cat >"$work/ping.xml" <<XML
<graph name="links_ping" domain="$domain">
  <topic name="bench/ping" reliability="$1" depth="100"/>
  <topic name="bench/pong" reliability="$1" depth="100"/>
  <component name="ping" type="bench/Ping" rate="$2">
    <output port="out" topic="bench/ping"/>
  </component>
  <component name="stats" type="bench/RoundTripStats">
    <input port="in" topic="bench/pong"/>
  </component>
</graph>
XML
}


# pingpong LOSS RELIABILITY RATE WARMUP COUNT SECONDS: RoundTripStats' lines in $work/out, and in
# $window_ms the time the ping ran after both sides had matched. The loss starts once they have
# (endpoint discovery through a lossy link took seconds), before the warm-up ends.
pingpong() {
  : >"$work/out"
  : >"$work/ping.log"
  : >"$work/echo.log"
  pingpong_graphs "$2" "$3"
  PLEXUS_LOG_LEVEL=debug ip netns exec $prefix-h1 "$plexus" run "$work/echo.xml" \
    --no-supervisor --output-dir "$work" --duration $(($6 + 10)) >"$work/echo.log" 2>&1 &
  local echo_pid=$!
  pids+=("$echo_pid")
  local start
  start=$(now_ms)
  PLEXUS_LOG_LEVEL=debug ip netns exec $prefix-h0 "$plexus" run "$work/ping.xml" \
    --no-supervisor --output-dir "$work" --duration "$6" --set "stats.warmup=$4" \
    --set "stats.count=$5" --set "stats.output=$work/out" >"$work/ping.log" 2>&1 &
  local ping_pid=$!
  pids+=("$ping_pid")
  wait_count "$work/ping.log" 'topic "bench/pong": matched a writer' 1 || true
  wait_count "$work/echo.log" 'topic "bench/ping": matched a writer' 1 || true
  window_ms=$(($6 * 1000 - ($(now_ms) - start)))
  if (($1 > 0)); then nft_loss "$1"; fi
  wait $ping_pid || true
  if (($1 > 0)); then ip netns exec $prefix-h0 nft delete table inet plexus_links; fi
  kill -INT $echo_pid 2>/dev/null || true
  wait $echo_pid || true
  pids=()
}
field() { grep "^$1 " "$work/out" | tr ' ' '\n' | sed -n "s/^$2=//p"; }

"$lan_script" down $prefix
"$lan_script" up $prefix 2
echo "| loss each way | reliability | one-way p50 us | one-way p99 us | pings without a pong | pongs/s at $flood_rate pings/s offered |"
echo "|---|---|---|---|---|---|"
for loss in $losses; do
  for reliability in reliable best_effort; do
    pingpong "$loss" $reliability 1000 500 "$pings" $((pings / 1000 + 4))
    p50=$(field plexus_dds.a_to_b p50_ns)
    p99=$(field plexus_dds.a_to_b p99_ns)
    measured=$(field plexus_dds.rtt count)
    lost=$(field plexus_dds.rtt lost)
    pingpong "$loss" $reliability "$flood_rate" 0 $((flood_rate * 10)) 5
    flood=$(field plexus_dds.rtt seen)
    printf '| %s %% | %s | %s | %s | %s of %s | %s |\n' "$loss" $reliability \
      "$(awk -v n="${p50:-}" 'BEGIN {if (n == "") print "-"; else printf "%.0f", n / 1000}')" \
      "$(awk -v n="${p99:-}" 'BEGIN {if (n == "") print "-"; else printf "%.0f", n / 1000}')" \
      "${lost:--}" "$((${measured:-0} + ${lost:-0}))" \
      "$(awk -v n="${flood:-0}" -v ms="$window_ms" 'BEGIN {printf "%.0f", n * 1000 / ms}')"
  done
done
