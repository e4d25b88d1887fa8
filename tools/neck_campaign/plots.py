#!/usr/bin/env python3
"""Figures of the soft-neck campaign (README.md), drawn with matplotlib.

    plots.py DIR    DIR/plots/: motor_step.png, bode.png (Figs. 5-7 style), open_loop.png
                    (Figs. 11-12), identification.png (Fig. 14), closed_loop.png (Figs. 18-19),
                    closed_loop_kinematics.png (Figs. 21-22), step_metrics.png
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


def series(directory, topic):
    """(seconds, values) of a std/CsvRecorder file of `topic` in `directory`."""
    rows = read_rows(os.path.join(directory, topic.replace("/", "_") + ".csv"))
    return [int(r["receive_time_ns"]) * 1e-9 for r in rows], [float(r["value"]) for r in rows]


def save(fig, plots, name):
    fig.tight_layout()
    path = os.path.join(plots, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def runs_of(results, experiment, orientation=None):
    return [r for r in results if r["experiment"] == experiment
            and (orientation is None or float(r["orientation_deg"]) == orientation)]


def colours(n):
    cmap = plt.get_cmap("viridis")
    return [cmap(i / max(1, n - 1)) for i in range(n)]


def plot_motor(directory, results, plots):
    run = runs_of(results, "motor_step")[0]
    rec = os.path.join(directory, run["recording"])
    target = float(run["target_deg"])
    models = read_rows(os.path.join(directory, "model_steps.csv"))
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    t, y = series(rec, "motor1/target_deg")
    ax.step(t, y, where="post", color="0.5", lw=1, label="target")
    t, y = series(rec, "motor1/position_deg")
    ax.plot(t, y, color="tab:red", lw=1.2, label="encoder (simulated drives, CANopen)")
    step_at = next(ti for ti, yi in zip(*series(rec, "motor1/target_deg")) if yi > 0)
    mt = [step_at + float(m["t_s"]) for m in models if float(m["t_s"]) <= 3]
    my = [target * float(m["motor"]) for m in models if float(m["t_s"]) <= 3]
    ax.plot(mt, my, "--", color="tab:blue", lw=1, label="eq. 5 on eq. 4, exact (no delay)")
    ax.set_xlim(step_at - 0.5, step_at + 3)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("motor 1 (deg)")
    ax.set_title("Motor loop step: overshoot %.1f %%, settling %.2f s" % (
        float(run["overshoot_percent"]), float(run["settling_s"])), fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, plots, "motor_step.png")


def plot_bode(directory, plots):
    rows = read_rows(os.path.join(directory, "bode.csv"))
    w = [float(r["w_rad_s"]) for r in rows]
    fig, axes = plt.subplots(2, 2, figsize=(9, 5.5), sharex="col")
    for col, (loop, title) in enumerate((("motor", "eq. 5 x eq. 4 (motor)"),
                                         ("imu", "eq. 18 x eq. 17 (IMU)"))):
        axes[0][col].semilogx(w, [float(r[loop + "_db"]) for r in rows], color="tab:blue")
        axes[0][col].axhline(0, color="0.5", lw=0.8)
        axes[1][col].semilogx(w, [float(r[loop + "_deg"]) for r in rows], color="tab:orange")
        axes[1][col].axhline(-180, color="0.5", lw=0.8)
        axes[0][col].set_title(title, fontsize=10)
        axes[0][col].set_ylabel("|L| (dB)")
        axes[1][col].set_ylabel("arg L (deg)")
        axes[1][col].set_xlabel("w (rad/s)")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3, which="both")
    fig.suptitle("Open-loop Bode diagrams of the two designs (Figs. 5, 17 style)")
    return save(fig, plots, "bode.png")


def plot_time_panels(directory, plots, runs, panels, name, title):
    """One panel per (topic, label), one line per payload."""
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 3.6), squeeze=False)
    for ax, (topic, label) in zip(axes[0], panels):
        for run, colour in zip(runs, colours(len(runs))):
            t, y = series(os.path.join(directory, run["recording"]), topic)
            if "orientation" in topic:  # in (-180, 180]: -0.001 deg is written as 359.999
                y = [-((-v + 180) % 360 - 180) for v in y]
            ax.plot(t, y, color=colour, lw=1, label="%s g" % run["payload_g"])
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title)
    return save(fig, plots, name)


def plot_metrics(results, plots):
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    for orientation in sorted({float(r["orientation_deg"]) for r in
                               runs_of(results, "closed_loop")}):
        runs = runs_of(results, "closed_loop", orientation)
        payload = [float(r["payload_g"]) for r in runs]
        for ax, column in zip(axes, ("overshoot_percent", "settling_s",
                                     "steady_state_error_deg")):
            ax.plot(payload, [float(r[column]) if r[column] else math.nan for r in runs], "o-",
                    label="orientation %g deg" % orientation)
    axes[0].axhspan(6.6, 10, color="tab:green", alpha=0.15, label="paper, 400-600 g")
    axes[1].axhspan(1.4, 2.2, color="tab:green", alpha=0.15, label="paper, 400-600 g")
    for ax, label in zip(axes, ("overshoot (%)", "settling time (s)", "steady-state error (deg)")):
        ax.set_xlabel("payload (g)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Section 7.3: 15 deg steps in closed loop")
    return save(fig, plots, "step_metrics.png")


def main(directory):
    plots = os.path.join(directory, "plots")
    os.makedirs(plots, exist_ok=True)
    results = read_rows(os.path.join(directory, "results.csv"))
    paths = [plot_motor(directory, results, plots), plot_bode(directory, plots)]
    paths.append(plot_time_panels(
        directory, plots, runs_of(results, "open_loop"),
        [("neck/inclination", "IMU inclination (deg)"),
         ("neck/kinematic_inclination", "kinematic inclination (deg)"),
         ("neck/orientation", "IMU orientation (deg)")],
        "open_loop.png", "Section 6: 15 deg in open loop (Figs. 11-12)"))
    paths.append(plot_time_panels(
        directory, plots, runs_of(results, "identification"),
        [("neck/identified_gain", "kn"), ("neck/identified_time_constant", "tau (s)")],
        "identification.png", "Fig. 14: RLS on the 0-10 deg ramp"))
    first = min(float(r["orientation_deg"]) for r in runs_of(results, "closed_loop"))
    closed = runs_of(results, "closed_loop", first)
    paths.append(plot_time_panels(
        directory, plots, closed,
        [("neck/inclination", "IMU inclination (deg)"), ("neck/orientation", "IMU orientation (deg)")],
        "closed_loop.png", "Section 7.3 at orientation %g deg (Figs. 18-19)" % first))
    paths.append(plot_time_panels(
        directory, plots, closed,
        [("neck/kinematic_inclination", "kinematic inclination (deg)"),
         ("neck/kinematic_orientation", "kinematic orientation (deg)")],
        "closed_loop_kinematics.png", "Closed loop, what the kinematics says (Figs. 21-22)"))
    paths.append(plot_metrics(results, plots))
    for path in paths:
        print(path)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
