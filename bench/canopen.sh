#!/usr/bin/env bash
# CAN and CANopen (docs/performance.md, "CAN and CANopen"): the master's cost per SYNC cycle with
# 3 and 32 drives (canopen_bench), SYNC to TPDO round trips through the buses against a raw UDP
# floor (can_latency), the real-time factor of three drives in lockstep at 100 Hz SYNC
# (plexus run bench/configs/canopen_three_drives.xml --sim, with and without DDS, interleaved),
# and that of the whole simulated soft neck (configs/neck/closed_loop.xml and open_loop.xml as a
# user runs them, recorder included: three simulated drives, the plant and its IMU, both loop
# levels). Builds first (bench/lib.sh); the summary lines go to $BENCH_OUT/results.txt.
#
#   bench/canopen.sh
#   env: BENCH_REPS (3)           repetitions of every measurement
#        CANOPEN_SIM_DURATION (600) simulated seconds of each lockstep run of the three drives
#        NECK_SIM_DURATION (60)   simulated seconds of each run of the neck's graphs
#        CAN_LATENCY_COUNT (20000) round trips per case and repetition
#        CAN_LATENCY_CPUS ("0,1 0,0") vCPU pairs (master,drive) of the latency runs
#        BENCH_OUT                output directory (default: a new /tmp/plexus_bench.*)
set -euo pipefail
source "$(dirname "$0")/lib.sh"

reps="${BENCH_REPS:-3}"
duration="${CANOPEN_SIM_DURATION:-600}"
neck_duration="${NECK_SIM_DURATION:-60}"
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
    plexus_canopen_plugin plexus_neck plexus_orientation >>"$bench_build/bench-build.log" 2>&1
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

# run_lockstep NAME GRAPH SECONDS: one run with DDS and one without, a summary line each. The
# host's own figure covers the run alone; the process's includes start and shutdown
# (participant creation and discovery teardown, about 0.15 s with DDS).
run_lockstep() {
  local name="$1" graph="$2" seconds="$3" dds start end run_factor dir
  for dds in "" "--no-dds"; do
    dir="$(mktemp -d "$out/run.XXXXXX")"
    start=$(date +%s%N)
    "$plexus_bin" run "$graph" --sim --duration "$seconds" $dds --output-dir "$dir" \
      >"$out/lockstep_run.log" 2>&1
    end=$(date +%s%N)
    rm -rf "$dir"
    run_factor=$(sed -n 's/.*(\([0-9]*\)x real time).*/\1/p' "$out/lockstep_run.log")
    awk -v d="$seconds" -v ns="$((end - start))" -v label="${dds:+no-dds}" -v rep="$rep" \
      -v name="$name" -v run_factor="$run_factor" \
      'BEGIN { printf "%s/%s rep=%d simulated_s=%d wall_s=%.3f real_time_factor=%.0f run_real_time_factor=%s\n",
               name, label == "" ? "dds" : label, rep, d, ns / 1e9, d / (ns / 1e9), run_factor }' \
      | tee -a "$results"
  done
}

echo "bench: $graph, $duration s simulated, $reps repetitions"
for ((rep = 1; rep <= reps; ++rep)); do
  run_lockstep canopen_three_drives "$graph" "$duration"
done

echo "bench: the simulated neck, configs/neck/{closed,open}_loop.xml, $neck_duration s simulated," \
  "$reps repetitions"
for ((rep = 1; rep <= reps; ++rep)); do
  run_lockstep neck_closed_loop "$bench_root/configs/neck/closed_loop.xml" "$neck_duration"
  run_lockstep neck_open_loop "$bench_root/configs/neck/open_loop.xml" "$neck_duration"
done
echo "bench: output in $out"
