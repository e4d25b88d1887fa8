#!/usr/bin/env bash
# The cost of DDS Security (docs/deployment.md, "Security"): one `plexus run` host on a network
# namespace of a LAN (tests/support/netns-lan.sh) writing a Float64 topic, and `plexus topic
# delay` / `topic hz` on another namespace reading it, unsecured and secured (PKI-DH, permissions,
# AES-GCM encryption of data, metadata and discovery, signed RTPS messages), side by side in one
# run. Latency: the delay from the sample's stamp to its receipt (both namespaces share the
# clock) at 1 kHz, for DURATION s (default 10); throughput: the rate received from a host writing
# as fast as its executor steps at 20 kHz.
# Needs root, iproute2 and openssl.
#   bench/security.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
plexus=$build/bin/plexus
lan_script=$root/tests/support/netns-lan.sh
duration=${DURATION:-10}
domain=189
prefix=plxsec$$
work=$(mktemp -d)
trap '"$lan_script" down $prefix; rm -rf "$work"' EXIT

"$lan_script" up $prefix 2 ""
for rate in 1000 20000; do
  cat >"$work/sensor$rate.xml" <<XML
<graph name="sensor">
  <component name="sensor" type="std/SignalSource" rate="$rate">
    <output port="y" topic="measurement"/>
  </component>
</graph>
XML
done
cat >"$work/bench.system.xml" <<XML
<system name="bench" domain="$domain">
  <process name="sensor" graph="sensor1000.xml"/>
</system>
XML
"$plexus" security create-keystore "$work/keystore" >/dev/null
"$plexus" security create-enclaves "$work/bench.system.xml" --keystore "$work/keystore" >/dev/null

# measure VERB RATE TOOL_OPTIONS HOST_OPTIONS: the summary of `topic VERB` ("delay", "hz") of a
# host writing at RATE Hz.
measure() {
  local verb=$1 rate=$2 tool_security=$3 host_security=$4
  # shellcheck disable=SC2086
  ip netns exec $prefix-h0 "$plexus" run "$work/sensor$rate.xml" --domain $domain \
    --no-supervisor --output-dir "$work" $host_security >/dev/null 2>&1 &
  local host=$!
  # shellcheck disable=SC2086
  ip netns exec $prefix-h1 "$plexus" topic $verb measurement --domain $domain \
    --duration "$duration" --timeout $((duration + 30)) $tool_security 2>/dev/null |
    tr '\n\t' '  ' | sed 's/  */ /g'
  kill -INT $host
  wait $host || true
}

secured_host="--keystore $work/keystore --enclave /bench/sensor"
secured_tool="--keystore $work/keystore --enclave /bench/tools"
echo "| measured across namespaces | without security | with security |"
echo "|---|---|---|"
echo "| delay at 1 kHz | $(measure delay 1000 "" "") | $(measure delay 1000 "$secured_tool" "$secured_host") |"
echo "| received rate, written at 20 kHz | $(measure hz 20000 "" "") | $(measure hz 20000 "$secured_tool" "$secured_host") |"
