#!/usr/bin/env python3
"""Turns the output directory of bench/run.sh into a Markdown report.

   python3 bench/summarize.py OUT_DIR [SECTION...]

SECTION is micro, control, hand, pingpong, sim, campaign or jitter (default: all, in that order).

Reads OUT_DIR/results.txt (one "<label> key=value ..." line per measurement, repetitions in the
order they ran), OUT_DIR/micro.json, OUT_DIR/control.json and OUT_DIR/hand.json (Google Benchmark) and
OUT_DIR/machine.txt. Every figure is the median over repetitions; a ratio is the ratio of those
medians, followed by the per-repetition ratios of neighbouring runs in brackets.
"""
import json
import statistics
import sys
from collections import defaultdict


def load_results(path):
    by_label = defaultdict(list)
    for line in open(path):
        words = line.split()
        if not words or words[0] == "run":
            continue
        fields = {}
        for word in words[1:]:
            key, _, value = word.partition("=")
            try:
                fields[key] = float(value)
            except ValueError:
                fields[key] = value
        by_label[words[0]].append(fields)
    return by_label


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def fmt(value, digits=1):
    return "n/a" if value is None else f"{value:.{digits}f}"


def ratio_text(numerators, denominators, digits=2):
    """Ratio of the medians, then the per-repetition ratios."""
    top, bottom = median(numerators), median(denominators)
    if top is None or not bottom:
        return "n/a"
    pairs = [f"{a / b:.{digits}f}" for a, b in zip(numerators, denominators) if b]
    return f"{top / bottom:.{digits}f} [{', '.join(pairs)}]"


def micro_section(path):
    try:
        data = json.load(open(path))
    except (OSError, ValueError):
        return ["(no micro.json: the Google Benchmark run failed; see micro.txt)"]
    # Median over the repetitions of every number of every benchmark.
    runs = defaultdict(list)
    for b in data["benchmarks"]:
        if b.get("run_type") == "iteration":
            runs[b["run_name"]].append(b)
    medians = {name: {key: median([r[key] for r in reps]) for key, value in reps[0].items()
                      if isinstance(value, (int, float))}
               for name, reps in runs.items()}
    repetitions = max((len(reps) for reps in runs.values()), default=0)
    lines = []
    hop = medians.get("BM_InProcessHop")
    pair = medians.get("BM_StampPair")
    lines += ["### (a) In-process hop, 64-byte sample, one host (lockstep executor)", "",
              "| measure | median | p99 | target | median / target |", "|---|---|---|---|---|"]
    if hop:
        lines.append(f"| Write() to reader's Step() in the same tick (ns) | {fmt(hop['hop_p50_ns'])} | "
                     f"{fmt(hop['hop_p99_ns'])} | < 1000 | {hop['hop_p50_ns'] / 1000:.3f} |")
        lines.append(f"| same, minus the cost of two TSC stamps ({fmt(hop['stamp_pair_ns'])} ns) | "
                     f"{fmt(hop['hop_net_p50_ns'])} | | < 1000 | |")
        lines.append(f"| whole Executor::Run() of one tick with both steps (ns, Google Benchmark time) | "
                     f"{fmt(hop['real_time'])} | | | |")
    if pair:
        lines.append(f"| two back-to-back TSC stamps (ns) | {fmt(pair['pair_p50_ns'])} | "
                     f"{fmt(pair['pair_p99_ns'])} | | |")
    lines += ["", "### (d) Executor overhead per component step (lockstep, no DDS)", "",
              "| components | kind | median per step (ns) | p99 per step (ns) | mean (ns) | target | median / target |",
              "|---|---|---|---|---|---|---|"]
    for name, kind in (("BM_ExecutorStep/100", "trivial"), ("BM_ExecutorStep/1000", "trivial"),
                       ("BM_ExecutorChainStep/100", "chain: read + write 64 B"),
                       ("BM_ExecutorChainStep/1000", "chain: read + write 64 B")):
        b = medians.get(name)
        if not b:
            continue
        target = "< 100" if kind == "trivial" else ""
        share = f"{b['step_p50_ns'] / 100:.2f}" if kind == "trivial" else ""
        lines.append(f"| {name.split('/')[1]} | {kind} | {fmt(b['step_p50_ns'])} | {fmt(b['step_p99_ns'])} | "
                     f"{fmt(b['step_mean_ns'])} | {target} | {share} |")
    lines.append(f"\n(Google Benchmark: {data['context'].get('num_cpus')} CPUs, "
                 f"libbenchmark built as {data['context'].get('library_build_type')}; medians of "
                 f"{repetitions} repetitions, interleaved at random.)")
    return lines


def pingpong_section(results):
    names = {"plexus_dds": "(b) Plexus, two `plexus` processes",
             "raw_udp": "(c) raw Fast DDS, Plexus QoS, UDPv4 only, listener",
             "raw_default": "(c') raw Fast DDS, Plexus QoS, default transports, listener",
             "raw_udp_thread": "model: raw + listener -> eventfd -> receiving thread",
             "raw_udp_thread_pub": "model: raw + receiving thread + publisher thread (Plexus' structure)"}
    lines = ["### (b), (c), (c') DDS hop between two processes, 64-byte sample, ping-pong", "",
             "One-way = RTT / 2. Medians over repetitions of each repetition's p50 and p99.", "",
             "| path | one-way p50 (us) | one-way p99 (us) | RTT p50 (us) | RTT p99 (us) | "
             "A->B p50 (us) | B->A p50 (us) | round trips | lost | p50 / (c) | p99 / (c) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    base = results.get("raw_udp.rtt", [])
    for label, title in names.items():
        runs = results.get(label + ".rtt")
        if not runs:
            continue
        a_to_b = results.get(label + ".a_to_b", [])
        b_to_a = results.get(label + ".b_to_a", [])
        p50 = [r["p50_ns"] / 2e3 for r in runs]
        p99 = [r["p99_ns"] / 2e3 for r in runs]
        ratio50 = ratio_text([r["p50_ns"] for r in runs], [r["p50_ns"] for r in base]) if base else "n/a"
        ratio99 = ratio_text([r["p99_ns"] for r in runs], [r["p99_ns"] for r in base]) if base else "n/a"
        lines.append(
            f"| {title} | {fmt(median(p50))} | {fmt(median(p99))} | "
            f"{fmt(median([r['p50_ns'] / 1e3 for r in runs]))} | {fmt(median([r['p99_ns'] / 1e3 for r in runs]))} | "
            f"{fmt(median([r['p50_ns'] / 1e3 for r in a_to_b]))} | {fmt(median([r['p50_ns'] / 1e3 for r in b_to_a]))} | "
            f"{int(sum(r['count'] for r in runs))} | {int(sum(r.get('lost', 0) for r in runs))} | "
            f"{ratio50} | {ratio99} |")
    lines.append("\nTargets: (b) / (c) <= 1.10 at the median, aiming at <= 1.0.")
    wakes = [(label, runs) for label, runs in results.items() if label.endswith(".wake")]
    if wakes:
        lines += ["", "Floor of one thread hop here: a thread asleep in epoll_wait() woken by another "
                  "thread's write() to an eventfd, once per millisecond.", "",
                  "| threads | p50 (us) | p99 (us) | wake-ups |", "|---|---|---|---|"]
        titles = {"eventfd_epoll_split.wake": "on two CPUs (pinned 0 and 1)",
                  "eventfd_epoll_same.wake": "on one CPU (both pinned to 0)",
                  "eventfd_epoll_any.wake": "unpinned"}
        for label, runs in wakes:
            lines.append(f"| {titles.get(label, label)} | {fmt(median([r['p50_ns'] / 1e3 for r in runs]))} | "
                         f"{fmt(median([r['p99_ns'] / 1e3 for r in runs]))} | {int(sum(r['count'] for r in runs))} |")
    return lines


def sim_section(results):
    lines = ["### (e) Simulated-time speed, configs/examples/closed_loop.xml, --sim --no-dds", "",
             "| graph | wall time (s) | simulated s per wall s | target | median / target |",
             "|---|---|---|---|---|"]
    for label, title in (("sim.closed_loop", "closed_loop.xml (with its CSV recorder)"),
                         ("sim.no_recorder", "the same without the recorder")):
        runs = results.get(label)
        if not runs:
            continue
        walls = [r["wall_ns"] / 1e9 for r in runs]
        speeds = [r["sim_s"] / w for r, w in zip(runs, walls)]
        lines.append(f"| {title} | {fmt(median(walls), 3)} | {fmt(median(speeds), 0)} "
                     f"[{', '.join(f'{s:.0f}' for s in speeds)}] | >= 1000 | {median(speeds) / 1000:.2f} |")
    lines.append("\nWall time of the whole `plexus run` process (start-up, plugin loading and "
                 "shutdown included).")
    return lines


def campaign_section(results):
    lines = ["### (g) PneuNet campaign, Table III in simulation (tools/pneunet_campaign)", "",
             "| workers | whole run (s) | 4 tunings (s) | trials | trials (s) | trials/s | "
             "ms per trial (one worker's) | target |",
             "|---|---|---|---|---|---|---|---|"]
    for jobs in (1, 2):
        runs = [r for r in results.get(f"campaign.jobs{jobs}", []) if r.get("exit") == 0]
        if not runs:
            continue
        walls = [r["wall_ns"] / 1e9 for r in runs]
        rates = [r["trials"] / r["trials_s"] for r in runs]
        lines.append(f"| {jobs} | {fmt(median(walls), 2)} [{', '.join(f'{w:.2f}' for w in walls)}] | "
                     f"{fmt(median([r['tuning_s'] for r in runs]), 2)} | {int(runs[0]['trials'])} | "
                     f"{fmt(median([r['trials_s'] for r in runs]), 2)} | {fmt(median(rates), 0)} | "
                     f"{fmt(median([r['per_trial_ms'] for r in runs]), 1)} | whole run < 60 s |")
    one, two = results.get("campaign.jobs1", []), results.get("campaign.jobs2", [])
    if one and two:
        lines.append("\nSpeed-up of the trials, 2 workers over 1: "
                     f"{ratio_text([r['trials_s'] for r in one], [r['trials_s'] for r in two])}.")
    lines.append("Whole run: wall time of the process, plugin loading and the tunings included.")
    return lines


def jitter_section(results):
    plexus = results.get("plexus_1khz.step_jitter", [])
    bare = results.get("bare_1khz.step_jitter", [])
    plexus_fifo = results.get("plexus_1khz_fifo.step_jitter", [])
    bare_fifo = results.get("bare_1khz_fifo.step_jitter", [])
    lines = ["### (f) Period jitter at 1 kHz, wall clock, |interval - 1 ms|", "",
             "| loop | p50 (us) | p99 (us) | p99.9 (us) | max (us) | intervals |", "|---|---|---|---|---|---|"]
    for title, runs in (("plexus component (bench/PeriodProbe, --no-dds)", plexus),
                        ("bare clock_nanosleep(TIMER_ABSTIME) loop", bare),
                        ("plexus component, executor at SCHED_FIFO 80", plexus_fifo),
                        ("bare loop under chrt -f 80", bare_fifo)):
        if not runs:
            continue
        lines.append(f"| {title} | {fmt(median([r['p50_ns'] / 1e3 for r in runs]), 2)} | "
                     f"{fmt(median([r['p99_ns'] / 1e3 for r in runs]), 2)} | "
                     f"{fmt(median([r['p999_ns'] / 1e3 for r in runs]), 2)} | "
                     f"{fmt(median([r['max_ns'] / 1e3 for r in runs]), 0)} | {int(sum(r['count'] for r in runs))} |")
    if plexus and bare:
        lines.append(f"\nRatio of p99s, plexus / bare: {ratio_text([r['p99_ns'] for r in plexus], [r['p99_ns'] for r in bare])} "
                     "(target <= 1.2); of p50s: "
                     f"{ratio_text([r['p50_ns'] for r in plexus], [r['p50_ns'] for r in bare])}.")
    if plexus_fifo and bare_fifo:
        lines.append(f"At SCHED_FIFO 80, ratio of p99s: {ratio_text([r['p99_ns'] for r in plexus_fifo], [r['p99_ns'] for r in bare_fifo])}; "
                     f"of p50s: {ratio_text([r['p50_ns'] for r in plexus_fifo], [r['p50_ns'] for r in bare_fifo])}.")
    return lines


def control_section(path):
    try:
        data = json.load(open(path))
    except (OSError, ValueError):
        return ["(no control.json: control_bench failed; see control.txt)"]
    lines = ["### Control step: std/FractionalPi against std/Pid's law (control_bench)", "",
             "| benchmark | CPU ns per step (median) | wall ns per step (median) | repetitions |",
             "|---|---|---|---|"]
    for b in sorted(data["benchmarks"], key=lambda b: b["run_name"]):
        if b.get("aggregate_name") == "median":
            lines.append(f"| {b['run_name']} | {fmt(b['cpu_time'])} | {fmt(b['real_time'])} | "
                         f"{b.get('repetitions', '')} |")
    return lines


def hand_section(path):
    try:
        data = json.load(open(path))
    except (OSError, ValueError):
        return ["(no hand.json: hand_cycle_bench failed; see hand.txt)"]
    runs = [b for b in data["benchmarks"] if b.get("run_type") == "iteration" and "median_ns" in b]
    if not runs:
        return ["(hand.json holds no finished run: see hand.txt)"]
    lines = ["### Pneumatic hand: estimation and control per 100 Hz cycle (hand_cycle_bench)", "",
             "| stage | ns per cycle (median of the repetitions' medians) |", "|---|---|"]
    for key, label in [("mekf_ns", "five orientation/FingerMekf"),
                       ("joint_angles_ns", "hand/JointAngles"),
                       ("control_ns", "hand/TrackingControl (12 DOF)"),
                       ("median_ns", "the cycle (median of the sums)"),
                       ("p99_ns", "the cycle, p99")]:
        lines.append(f"| {label} | {fmt(median([r[key] for r in runs]), 0)} |")
    lines += ["", f"Share of one core at 100 Hz: {fmt(median([r['core_percent'] for r in runs]), 3)} % "
              "(target: well under 5 %); estimate error at the end "
              f"{fmt(median([r['estimate_error_deg'] for r in runs]), 2)} deg; {len(runs)} repetitions."]
    return lines


def main():
    out = sys.argv[1]
    results = load_results(f"{out}/results.txt")
    try:
        machine = open(f"{out}/machine.txt").read().strip()
    except OSError:
        machine = "unknown"
    lines = ["## Benchmark report", "", machine, ""]
    sections = {"micro": lambda: micro_section(f"{out}/micro.json"),
                "control": lambda: control_section(f"{out}/control.json"),
                "hand": lambda: hand_section(f"{out}/hand.json"),
                "pingpong": lambda: pingpong_section(results),
                "sim": lambda: sim_section(results),
                "campaign": lambda: campaign_section(results),
                "jitter": lambda: jitter_section(results)}
    for name in sys.argv[2:]:
        if name not in sections:
            sys.exit(f"summarize.py: no section {name!r}; sections: {', '.join(sections)}")
    for name in sys.argv[2:] or sections:
        lines += sections[name]() + [""]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
