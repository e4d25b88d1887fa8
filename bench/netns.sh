#!/usr/bin/env bash
# Time to match across machines for each discovery choice (docs/deployment.md, "Discovery"):
# a `plexus run` host on one network namespace of a LAN (tests/support/netns-lan.sh) and
# `plexus topic echo --once` on another, started together: the time from their start to the
# tool's first sample of the host's topic (both processes' start, discovery, one 100 Hz sample).
# Median of RUNS (default 5).
# Needs root, iproute2, nftables and fast-discovery-server (fastdds-tools).
#   bench/netns.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
plexus=$build/bin/plexus
lan_script=$root/tests/support/netns-lan.sh
runs=${RUNS:-5}
domain=195
prefix=plxbench$$
work=$(mktemp -d)
trap '"$lan_script" down $prefix; rm -rf "$work"' EXIT

graph() {  # graph FILE DISCOVERY
  cat >"$1" <<XML
<graph name="sensor" domain="$domain">
  $2
  <component name="sensor" type="std/SignalSource" rate="100">
    <output port="y" topic="measurement"/>
  </component>
</graph>
XML
}

# measure LABEL MULTICAST DISCOVERY_XML TOOL_OPTIONS...: prints the label, the median time to the
# first sample in ms, and how many runs got none within 10 s.
measure() {
  local label=$1 multicast=$2 discovery=$3
  shift 3
  "$lan_script" down $prefix
  "$lan_script" up $prefix 3 $multicast
  if [[ $discovery == *server* ]]; then
    ip netns exec $prefix-h2 fast-discovery-server -i 0 -l 10.200.0.3 -p 11811 >/dev/null &
  fi
  graph "$work/sensor.xml" "$discovery"
  local times=() missed=0
  for ((i = 0; i < runs; i++)); do
    ip netns exec $prefix-h0 "$plexus" run "$work/sensor.xml" --no-supervisor \
      --output-dir "$work" >/dev/null 2>&1 &
    local host=$!
    local start end
    start=$(date +%s%N)
    if ip netns exec $prefix-h1 "$plexus" topic echo measurement --once --domain $domain \
        --timeout 10 "$@" >/dev/null 2>&1; then
      end=$(date +%s%N)
      times+=($(((end - start) / 1000000)))
    else
      missed=$((missed + 1))
    fi
    kill -INT $host
    wait $host || true
  done
  local median="-"
  if ((${#times[@]})); then
    median=$(printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  fi
  printf '| %s | %s | %d of %d |\n' "$label" "$median" "$missed" "$runs"
}

echo "| discovery | first sample after both start, median ms | runs without a sample in 10 s |"
echo "|---|---|---|"
measure "simple, multicast" "" ""
measure "simple, multicast dropped" no-multicast ""
measure "static peers, multicast dropped" no-multicast \
  '<discovery mode="static" peers="10.200.0.2"/>' --static-peers 10.200.0.1
measure "server, multicast dropped" no-multicast \
  '<discovery mode="server" servers="10.200.0.3:11811"/>' --discovery-server 10.200.0.3:11811
