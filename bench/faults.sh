#!/usr/bin/env bash
# Fault recovery between real processes (docs/performance.md, "Faults"): how long after a host
# crashes its supervisor's safe value reaches another process' DDS reader, and how long after a
# writer is killed its readers notice, for several liveliness leases (bench/fault/fault_bench.cpp).
# Builds first (bench/lib.sh); prints one line per run and a summary line per case.
#
#   bench/faults.sh
#   env: FAULT_RUNS (10)              runs per case
#        FAULT_LEASES ("100 250 1000") liveliness leases in ms; 0 adds the no-lease case (the
#                                      participant lease, about 20 s a run)
#        FAULT_DOMAIN (207)            DDS domain
#        BENCH_OUT                     output directory (default: a new /tmp/plexus_bench.*); the
#                                      summary lines are appended to its results.txt
set -euo pipefail
source "$(dirname "$0")/lib.sh"

runs="${FAULT_RUNS:-10}"
leases="${FAULT_LEASES:-100 250 1000}"
domain="${FAULT_DOMAIN:-207}"
out="${BENCH_OUT:-$(mktemp -d /tmp/plexus_bench.XXXXXX)}"
mkdir -p "$out"
results="$out/results.txt"

if [[ "${PLEXUS_BENCH_NO_BUILD:-0}" != 1 ]]; then
  bench_ensure_build
  cmake --build "$bench_build" -j"$(nproc)" --target fault_bench test_misbehaving \
    >>"$bench_build/bench-build.log" 2>&1
fi
bench_note_machine | tee "$out/machine.txt"
plugin="$(find "$bench_build/tests/cli/test_plugins" -name 'libtest_misbehaving.so' | head -1)"
[[ -f "$plugin" ]] || { echo "bench: missing the test plugin test/Misbehaving" >&2; exit 1; }

echo "bench: crash to safe value, $runs runs"
"$bench_bin/fault_bench" crash --plexus "$plexus_bin" --plugin "$plugin" --runs "$runs" \
  --domain "$domain" | tee -a "$out/faults.txt" | tail -1 | tee -a "$results"
for lease in $leases; do
  echo "bench: killed writer to lost source, liveliness lease $lease ms, $runs runs"
  "$bench_bin/fault_bench" dead-peer --plexus "$plexus_bin" --lease-ms "$lease" --runs "$runs" \
    --domain "$domain" | tee -a "$out/faults.txt" | tail -1 | tee -a "$results"
done
echo "bench: output in $out"
