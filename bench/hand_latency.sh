#!/usr/bin/env bash
# The pneumatic hand's hub-to-valve latency of one control cycle on the wall clock, through the
# real interfaces (docs/performance.md, "The pneumatic hand"): hand_hub_sim on loopback UDP ->
# hand/SensorHub -> five orientation/FingerMekf -> hand/JointAngles -> hand/TrackingControl ->
# hand/ValveTerminal -> hand_valve_sim over UDP, three processes (bench/configs/hand_latency.xml:
# configs/hand/hardware.xml with the references). Stimulus and response: hand_hub_sim bends the
# upper ring phalanx's sensor by 0.2 rad five times a second (--stimulus 8) and logs when each
# move's first frame went out; hand_valve_sim logs every SETPOINT it receives; both stamp with
# CLOCK_MONOTONIC. bench/hand_latency.py finds each move's first setpoint that answers it and
# prints the percentiles, the parts (hub to pick-up, pick-up to the controller's output, that to
# the terminal) and the checks (moves without an answer, answers of the wrong sign, answers at
# sham times with no move). Builds first (bench/lib.sh); the summary line goes to
# $BENCH_OUT/results.txt.
#
#   bench/hand_latency.sh
#   env: HAND_LATENCY_DURATION (110)  seconds of the graph (5 moves a second; the first 2 s are
#                                     not counted)
#        HAND_LATENCY_THRESHOLD_PA (1000) a setpoint change that counts as an answer
#        HAND_LATENCY_PORTS ("17781 17777 17776") the host's hub port, the terminal's port, the
#                                     host's terminal port (loopback)
#        BENCH_OUT                    output directory (default: a new /tmp/plexus_bench.*)
set -euo pipefail
source "$(dirname "$0")/lib.sh"

duration="${HAND_LATENCY_DURATION:-110}"
threshold="${HAND_LATENCY_THRESHOLD_PA:-1000}"
read -r hub_port valve_port local_port <<<"${HAND_LATENCY_PORTS:-17781 17777 17776}"
out="${BENCH_OUT:-$(mktemp -d /tmp/plexus_bench.XXXXXX)}"
mkdir -p "$out"
run="$out/hand_latency"
rm -rf "$run"
mkdir -p "$run"

if [[ "${PLEXUS_BENCH_NO_BUILD:-0}" != 1 ]]; then
  bench_ensure_build
  cmake --build "$bench_build" -j"$(nproc)" --target hand_hub_sim hand_valve_sim plexus_hand \
    plexus_orientation >>"$bench_build/bench-build.log" 2>&1
fi
bench_note_machine | tee "$out/machine.txt"

# Each chip's profile as an earlier run would have saved it, under hand_hub_sim's UNIQUE_IDs
# (0xA0, zeros, the id): the hub component reports a chip on a restored profile calibrated, so
# criterion (1) passes its samples (plugins/hand/sensor_hub/README.md, "Calibration").
mkdir -p "$run/calibration"
for id in $(seq 0 10); do
  printf '%044d\n' 0 >"$run/calibration/bno055-a0$(printf '%028d%02x' 0 "$id").calib"
done

# The simulators outlive the graph by a few seconds; each is stopped by its own --duration.
"$bench_build/bin/hand_valve_sim" --port "$valve_port" --setpoint-log "$run/valve.log" \
  --duration $((duration + 6)) >"$run/valve.out" 2>&1 &
valve_pid=$!
"$bench_build/bin/hand_hub_sim" udp "$hub_port" --stimulus 8 --stimulus-low 0.6 \
  --stimulus-period 0.4 --stimulus-log "$run/hub.log" --duration $((duration + 6)) \
  >"$run/hub.out" 2>&1 &
hub_pid=$!
sleep 1
# Graph time is CLOCK_MONOTONIC plus CLOCK_REALTIME - CLOCK_MONOTONIC taken as the executor
# starts: the same difference, read here just before, relates the recordings to the logs.
python3 -c 'import time; print(time.clock_gettime_ns(time.CLOCK_REALTIME) - time.clock_gettime_ns(time.CLOCK_MONOTONIC))' \
  >"$run/graph_offset_ns"
echo "bench: hub-to-valve latency, $duration s on the wall clock"
"$plexus_bin" run "$bench_root/bench/configs/hand_latency.xml" --duration "$duration" --no-dds \
  --output-dir "$run/graph" --set hub.link="udp:127.0.0.1:$hub_port" \
  --set hub.calibration_dir="$run/calibration" \
  --set valves.port="$valve_port" --set valves.local_port="$local_port" >"$run/graph.log" 2>&1 ||
  { tail -20 "$run/graph.log" >&2; echo "bench: the graph failed (log: $run/graph.log)" >&2; }
wait "$hub_pid" "$valve_pid"
python3 "$bench_root/bench/hand_latency.py" "$run" --threshold "$threshold" | tee "$run/report.txt"
grep '^hand_latency ' "$run/report.txt" >>"$out/results.txt"
echo "bench: output in $out"
