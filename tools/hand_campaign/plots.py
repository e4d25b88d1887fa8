#!/usr/bin/env python3
"""Figures of the hand campaign (README.md), drawn with matplotlib.

    plots.py DIR    DIR/plots/: estimation_error.png (Fig. 3: each estimator's error over time,
                    first repetition per placement), tracking.png (Figs. 5-6: the lower ring
                    phalanx's true angle against its reference per case, open and closed loop,
                    with and without anti-windup),
                    tracking_all.png (every DOF's step and sine against its reference)
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(directory, topic, column="value", scale=1.0):
    """(seconds, values) of a std/CsvRecorder file of `topic` in `directory`."""
    rows = read_rows(os.path.join(directory, topic.replace("/", "_") + ".csv"))
    return ([int(r["receive_time_ns"]) * 1e-9 for r in rows],
            [float(r[column]) * scale for r in rows])


def save(fig, plots, name):
    fig.tight_layout()
    path = os.path.join(plots, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_estimation(directory, results, plots):
    recorded = sorted({(r["placement"], r["recording"]) for r in results
                       if r["experiment"] == "estimation" and r["recording"]})
    fig, axes = plt.subplots(len(recorded), 1, figsize=(8, 2.8 * len(recorded)), squeeze=False)
    deg = 180 / math.pi
    for ax, (placement, recording) in zip(axes[:, 0], recorded):
        rec = os.path.join(directory, recording)
        for topic, label, colour in (("hand/campaign_error/ring_mekf", "MEKF, every check", "tab:blue"),
                                     ("hand/campaign_error/ring_mekf_unchecked", "MEKF, no check",
                                      "tab:orange"),
                                     ("hand/campaign_error/bno", "BNO fusion", "tab:red")):
            t, y = series(rec, topic, scale=deg)
            ax.plot(t, y, color=colour, lw=0.8, label=label)
        ax.set_title("r_1 orientation error, %s (first seed)" % placement, fontsize=10)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("error (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return save(fig, plots, "estimation_error.png")


def plot_tracking(directory, results, plots):
    runs = [r for r in results if r["experiment"] in ("tracking", "closed_loop")]
    cases = sorted({r["case"] for r in runs}, key=[r["case"] for r in runs].index)
    fig, axes = plt.subplots(len(cases), 1, figsize=(8, 2.6 * len(cases)), squeeze=False)
    deg = 180 / math.pi
    for ax, case in zip(axes[:, 0], cases):
        for run in (r for r in runs if r["case"] == case):
            rec = os.path.join(directory, run["recording"])
            closed = run["experiment"] == "closed_loop"
            if run["anti_windup"] == "clamping" and not closed:
                t, y = series(rec, "hand/reference/ring_lower", scale=deg)
                ax.step(t, y, where="post", color="0.4", lw=1, label="reference")
            # The true angle: in the closed loop hand/joint_angles is the estimate.
            t, y = series(rec, "hand/true_joint_angles" if closed else "hand/joint_angles",
                          "rad[8]", deg)
            ax.plot(t, y, lw=1, ls="--" if closed else "-",
                    label="r_1, %s loop, anti-windup %s" % ("closed" if closed else "open",
                                                           run["anti_windup"]))
        ax.set_title(case, fontsize=10)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("angle (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return save(fig, plots, "tracking.png")


DOFS = ["thumb_swivel", "thumb_lower", "thumb_upper", "index_swivel", "index_lower",
        "index_upper", "middle_lower", "middle_upper", "ring_lower", "ring_upper",
        "little_lower", "little_upper"]  # plugins/hand/layout/hand_layout.h's order


def plot_tracking_all(directory, results, plots):
    runs = {}
    for r in results:
        if r["experiment"] == "tracking_all" and r["anti_windup"] == "clamping":
            runs[r["case"]] = r["recording"]
    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 3.4 * len(runs)), squeeze=False)
    deg = 180 / math.pi
    cmap = plt.get_cmap("tab20")
    for ax, (case, recording) in zip(axes[:, 0], runs.items()):
        rec = os.path.join(directory, recording)
        for d, dof in enumerate(DOFS):
            t, y = series(rec, "hand/joint_angles", "rad[%d]" % d, deg)
            ax.plot(t, y, lw=0.9, color=cmap(d), label=dof)
            t, y = series(rec, "hand/reference/" + dof, scale=deg)
            ax.plot(t, y, lw=0.6, ls="--", color=cmap(d))
        ax.set_title("every DOF, %s (dashed: references)" % case, fontsize=10)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("angle (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=4)
    return save(fig, plots, "tracking_all.png")


def main(directory):
    plots = os.path.join(directory, "plots")
    os.makedirs(plots, exist_ok=True)
    results = read_rows(os.path.join(directory, "results.csv"))
    paths = [plot_estimation(directory, results, plots)]
    if any(r["experiment"] == "tracking" for r in results):
        paths.append(plot_tracking(directory, results, plots))
    if any(r["experiment"] == "tracking_all" for r in results):
        paths.append(plot_tracking_all(directory, results, plots))
    for path in paths:
        print(path)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
