#!/usr/bin/env python3
"""The hand's hub-to-valve latency from bench/hand_latency.sh's logs.

   python3 bench/hand_latency.py RUN_DIR [--threshold PA] [--skip S] [--window S]

RUN_DIR holds hub.log (hand_hub_sim --stimulus-log: per move of the stimulated sensor, the
CLOCK_MONOTONIC ns just after its first frame was sent and the direction, 1 up, -1 back),
valve.log (hand_valve_sim --setpoint-log: per SETPOINT received, the CLOCK_MONOTONIC ns, seq, mode
and twelve absolute pressures), graph_offset_ns (graph time minus CLOCK_MONOTONIC) and the
graph's recordings (graph/recording/hand_imu_ring_upper.csv, hand_setpoints.csv).

A move's answer is the first SETPOINT after the move's frame whose upper ring channel differs by
more than the threshold from the last one before it. A bend up raises the estimated angle above
the reference, so the controller lowers the pressure: an answer of the other sign is counted as
wrong. The same detector run at sham times, 0.13 s after each move (80 ms after it ended, no move
near), must find nothing: a detection there is counted as a false answer. Moves in the first
--skip seconds of setpoints (start-up) and after the last (the simulators outlive the graph) are
not counted; a move without an answer within --window is missed. SAFE datagrams are left out.
Prints the figures and one line "hand_latency key=value ..." for results.txt.
"""
import argparse
import bisect
import csv
import math
import statistics

CHANNEL = 9           # ring_upper, the layout's DOF order
GYRO_Y = 4            # hand/imu/<sensor> CSV column: angular_velocity.y
GYRO_THRESHOLD = 2.0  # rad/s: half the stimulus rate
SHAM_DELAY_NS = 130_000_000


def read_rows(path):
    return [line.split() for line in open(path) if line.strip() and not line.startswith("#")]


def percentile(values, fraction):
    ordered = sorted(values)
    index = min(len(ordered), max(1, math.ceil(fraction * len(ordered)))) - 1
    return ordered[index]


def first_answer(times, values, after_ns, window_ns, threshold):
    """(index, sign) of the first value after `after_ns` that differs from the last one before it
    by more than `threshold`, within the window; (None, 0) when none does."""
    start = bisect.bisect_right(times, after_ns)
    if start == 0:
        return None, 0
    baseline = values[start - 1]
    for i in range(start, len(times)):
        if times[i] > after_ns + window_ns:
            break
        if abs(values[i] - baseline) > threshold:
            return i, 1 if values[i] > baseline else -1
    return None, 0


def stats_ms(values):
    return {"median": statistics.median(values) / 1e6, "p90": percentile(values, 0.9) / 1e6,
            "p99": percentile(values, 0.99) / 1e6, "max": max(values) / 1e6,
            "min": min(values) / 1e6}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run")
    parser.add_argument("--threshold", type=float, default=1000.0)
    parser.add_argument("--skip", type=float, default=2.0)
    parser.add_argument("--window", type=float, default=0.05)
    args = parser.parse_args()
    moves = [(int(r[0]), int(r[1])) for r in read_rows(f"{args.run}/hub.log")]
    # PRESSURE only: a SAFE datagram's pressures are ignored by the terminal (the host sends SAFE
    # as it stops).
    setpoints = [r for r in read_rows(f"{args.run}/valve.log") if r[2] == "1"]
    valve_ns = [int(r[0]) for r in setpoints]
    valve_pa = [float(r[3 + CHANNEL]) for r in setpoints]
    if not moves or not setpoints:
        raise SystemExit(f"hand_latency.py: no moves ({len(moves)}) or no setpoints "
                         f"({len(setpoints)}) in {args.run}")
    window_ns = int(args.window * 1e9)
    # Moves while the host ran: after the start-up, and with a whole window before its end.
    counted = [m for m in moves
               if valve_ns[0] + int(args.skip * 1e9) <= m[0] <= valve_ns[-1] - window_ns]

    latencies, answered, missed, wrong, false_answers = [], [], 0, 0, 0
    for send_ns, direction in counted:
        index, sign = first_answer(valve_ns, valve_pa, send_ns, window_ns, args.threshold)
        if index is None:
            missed += 1
            continue
        if sign != -direction:
            wrong += 1
            continue
        latencies.append(valve_ns[index] - send_ns)
        answered.append((send_ns, valve_ns[index]))
        sham_index, _ = first_answer(valve_ns, valve_pa, send_ns + SHAM_DELAY_NS, window_ns,
                                     args.threshold)
        false_answers += sham_index is not None
    if not latencies:
        raise SystemExit(f"hand_latency.py: none of {len(counted)} moves was answered "
                         f"({missed} missed, {wrong} of the wrong sign)")

    # The parts, from the graph's recordings (graph time = CLOCK_MONOTONIC + offset).
    offset = int(open(f"{args.run}/graph_offset_ns").read())
    recording = f"{args.run}/graph/recording"
    imu = list(csv.reader(open(f"{recording}/hand_imu_ring_upper.csv")))[1:]
    moving_ns = [int(r[0]) - offset for r in imu if abs(float(r[GYRO_Y])) > GYRO_THRESHOLD]
    control = list(csv.reader(open(f"{recording}/hand_setpoints.csv")))[1:]
    control_ns = [int(r[0]) - offset for r in control]
    control_pa = [float(r[3 + CHANNEL]) for r in control]
    pickup, compute, out = [], [], []
    for send_ns, received_ns in answered:
        i = bisect.bisect_left(moving_ns, send_ns)
        if i == len(moving_ns) or moving_ns[i] > received_ns:
            continue
        j, _ = first_answer(control_ns, control_pa, moving_ns[i] - 1, window_ns, args.threshold)
        if j is None or control_ns[j] > received_ns:
            continue
        pickup.append(moving_ns[i] - send_ns)
        compute.append(control_ns[j] - moving_ns[i])
        out.append(received_ns - control_ns[j])

    total = stats_ms(latencies)
    print(f"moves counted {len(counted)}, answered {len(latencies)}, missed {missed}, "
          f"wrong sign {wrong}, false answers at sham times {false_answers} "
          f"(threshold {args.threshold:.0f} Pa, window {args.window * 1e3:.0f} ms)")
    print("hub send -> terminal receive, ms: " +
          ", ".join(f"{k} {v:.3f}" for k, v in total.items()))
    for name, values in [("hub send -> SensorHub's step that wrote the sample (UDP, 200 Hz poll)",
                          pickup),
                         ("-> the controller's step whose setpoint answers (100 Hz tick, filters)",
                          compute),
                         ("-> terminal receive (ValveTerminal's step, UDP)", out)]:
        if values:
            print(f"  {name}, ms: " + ", ".join(f"{k} {v:.3f}" for k, v in stats_ms(values).items()))
    print(f"  parts found for {len(pickup)} of {len(latencies)} answers")
    print(f"hand_latency count={len(latencies)} missed={missed} wrong={wrong} "
          f"false={false_answers} p50_ns={int(statistics.median(latencies))} "
          f"p90_ns={percentile(latencies, 0.9)} p99_ns={percentile(latencies, 0.99)} "
          f"max_ns={max(latencies)} min_ns={min(latencies)}"
          + (f" pickup_p50_ns={int(statistics.median(pickup))} "
             f"compute_p50_ns={int(statistics.median(compute))} "
             f"out_p50_ns={int(statistics.median(out))}" if pickup else ""))


if __name__ == "__main__":
    main()
