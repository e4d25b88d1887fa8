#!/usr/bin/env bash
# CAN and CANopen (docs/performance.md, "CAN and CANopen"): the master's cost per SYNC cycle with
# 3 and 32 drives (canopen_bench), SYNC to TPDO round trips through the buses against a raw UDP
# floor (can_latency), and the real-time factor of three drives in lockstep at 100 Hz SYNC
# (plexus run bench/configs/canopen_three_drives.xml --sim, with and without DDS, interleaved).
# Builds first (bench/lib.sh); the summary lines go to $BENCH_OUT/results.txt.
#
#   bench/canopen.sh
#   env: BENCH_REPS (3)           repetitions of every measurement
#        CANOPEN_SIM_DURATION (600) simulated seconds of each lockstep run
#        CAN_LATENCY_COUNT (20000) round trips per case and repetition
#        CAN_LATENCY_CPUS ("0,1 0,0") vCPU pairs (master,drive) of the latency runs
#        BENCH_OUT                output directory (default: a new /tmp/plexus_bench.*)
set -euo pipefail
source "$(dirname "$0")/lib.sh"

reps="${BENCH_REPS:-3}"
duration="${CANOPEN_SIM_DURATION:-600}"
count="${CAN_LATENCY_COUNT:-20000}"
cpu_pairs="${CAN_LATENCY_CPUS:-0,1 0,0}"
out="${BENCH_OUT:-$(mktemp -d /tmp/plexus_bench.XXXXXX)}"
mkdir -p "$out"
results="$out/results.txt"
# The three drives alone: configs/canopen/three_drives_sim.xml adds a CSV recorder of every
# position, whose file writing dominates a lockstep run (and fills the run directory).
graph="$bench_root/bench/configs/canopen_three_drives.xml"

if [[ "${PLEXUS_BENCH_NO_BUILD:-0}" != 1 ]]; then
  bench_ensure_build
  cmake --build "$bench_build" -j"$(nproc)" --target canopen_bench can_latency \
    plexus_canopen_plugin >>"$bench_build/bench-build.log" 2>&1
fi
bench_note_machine | tee "$out/machine.txt"

echo "bench: master cost per SYNC cycle, 3 and 32 drives, $reps repetitions"
"$bench_bin/canopen_bench" --benchmark_repetitions="$reps" \
  --benchmark_enable_random_interleaving=true --benchmark_out="$out/canopen.json" \
  --benchmark_out_format=json | tee "$out/canopen_bench.txt"

for cpus in $cpu_pairs; do
  echo "bench: SYNC to TPDO round trips, vCPUs $cpus, $reps repetitions of $count"
  "$bench_bin/can_latency" --count "$count" --reps "$reps" --cpus "$cpus" \
    | tee -a "$out/can_latency.txt" | grep '/median ' | tee -a "$results"
done

echo "bench: $graph, $duration s simulated, $reps repetitions"
for ((rep = 1; rep <= reps; ++rep)); do
  for dds in "" "--no-dds"; do
    start=$(date +%s%N)
    "$plexus_bin" run "$graph" --sim --duration "$duration" $dds >"$out/canopen_run.log" 2>&1
    end=$(date +%s%N)
    label="${dds:+no-dds}"
    # The host's own figure covers the run alone; the process's includes start and shutdown
    # (participant creation and discovery teardown, about 0.15 s with DDS).
    run_factor=$(sed -n 's/.*(\([0-9]*\)x real time).*/\1/p' "$out/canopen_run.log")
    awk -v d="$duration" -v ns="$((end - start))" -v label="${label:-dds}" -v rep="$rep" \
      -v run_factor="$run_factor" \
      'BEGIN { printf "canopen_three_drives/%s rep=%d simulated_s=%d wall_s=%.3f real_time_factor=%.0f run_real_time_factor=%s\n",
               label, rep, d, ns / 1e9, d / (ns / 1e9), run_factor }' | tee -a "$results"
  done
done
echo "bench: output in $out"
