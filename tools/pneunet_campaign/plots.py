#!/usr/bin/env python3
"""Plots of the PneuNet campaign (README.md) and of one PneuNet run, drawn with matplotlib.

    plots.py campaign DIR        DIR/plots/: fig6_convergence.png (the tunings' traces),
                                 fig7-9_response_<f>hz.png (trial 1 of each controller),
                                 fig10_boxplots.png (metric (7) per frequency)
    plots.py response DIR PNG    reference and angle recorded by std/CsvRecorder in DIR
"""
import argparse
import csv
import math
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402

VARIANTS = [("ordinary", "Ordinary"), ("piecewise", "Piecewise"), ("fuzzy", "Fuzzy")]
TUNINGS = [("manual", "manual"), ("automatic", "automatic")]
# The study's figures for the frequencies they show; any other gets a figure of its own.
RESPONSE_FIGURES = {0.05: 7, 0.5: 8, 5.0: 9}


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_series(directory, topic):
    """(seconds, values) of a recorder file; time from the first sample of the run's reference."""
    rows = read_rows(os.path.join(directory, topic + ".csv"))
    return [int(r["receive_time_ns"]) for r in rows], [float(r["value"]) for r in rows]


def draw_response(axes, directory, lead_in_s=None):
    ref_t, ref = read_series(directory, "reference")
    ang_t, ang = read_series(directory, "angle")
    t0 = min(ref_t[0], ang_t[0])
    axes.plot([(t - t0) * 1e-9 for t in ref_t], ref, color="tab:blue", lw=1, label="reference")
    axes.plot([(t - t0) * 1e-9 for t in ang_t], ang, color="tab:red", lw=1, label="angle (sensor)")
    if lead_in_s:
        axes.axvspan(0, lead_in_s, color="0.9", zorder=0, label="lead-in (not measured)")
    axes.set_xlabel("time (s)")
    axes.set_ylabel("angle (deg)")
    axes.grid(alpha=0.3)


def plot_convergence(directory, plots):
    tunings = read_rows(os.path.join(directory, "tunings.csv"))
    fig, axes = plt.subplots(1, len(tunings), figsize=(4.2 * len(tunings), 3.4), squeeze=False)
    for index, (ax, tuning) in enumerate(zip(axes[0], tunings)):
        # Candidates refused without an experiment (a negative gain: error inf) are not shown.
        trace = [r for r in read_rows(os.path.join(directory, tuning["trace_file"]))
                 if math.isfinite(float(r["error"]))]
        experiments = [int(r["experiment"]) for r in trace]
        for gain, color in (("kp", "tab:blue"), ("ki", "tab:orange"), ("kd", "tab:green")):
            if gain in trace[0]:
                ax.plot(experiments, [float(r[gain]) for r in trace], color=color,
                        label=gain.replace("k", "K_"))
        what = ("15, 45, 75, 90 deg" if tuning["references"] == "full range"
                else tuning["references"] + " deg")
        ax.set_title("(%s) %s: Kp %.2f, Ki %.2f, Kd %.2f" % (
            "abcdefgh"[index], what, float(tuning["kp"]), float(tuning["ki"]), float(tuning["kd"])),
            fontsize=9)
        ax.set_xlabel("experiment")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("gain")
    axes[0][0].legend()
    fig.suptitle("Coordinate-descent convergence (Fig. 6)")
    fig.tight_layout()
    path = os.path.join(plots, "fig6_convergence.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [path]


def plot_boxes(results, plots):
    frequencies = sorted({float(r["frequency_hz"]) for r in results})
    columns = min(4, len(frequencies))
    rows = math.ceil(len(frequencies) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.6 * rows), squeeze=False)
    labels, colors = [], []
    for tuning, tuning_label in TUNINGS:
        for variant, variant_label in VARIANTS:
            labels.append((tuning, variant, "%s\n%s" % (variant_label, tuning_label)))
            colors.append("tab:blue" if tuning == "manual" else "tab:orange")
    for ax, frequency in zip(axes.flat, frequencies):
        data = [[float(r["error_deg"]) for r in results
                 if float(r["frequency_hz"]) == frequency and r["tuning"] == t and r["variant"] == v]
                for t, v, _ in labels]
        boxes = ax.boxplot(data, patch_artist=True, widths=0.6,
                           medianprops={"color": "black"}, flierprops={"markersize": 3})
        for patch, color in zip(boxes["boxes"], colors):
            patch.set_facecolor(color)
            patch.set_alpha(0.5)
        # Fig. 10's dots: the medians.
        ax.plot(range(1, len(data) + 1), [statistics.median(d) for d in data], "k.", ms=6)
        ax.set_xticks(range(1, len(labels) + 1), [label for _, _, label in labels], fontsize=7)
        ax.set_title("%g Hz" % frequency)
        ax.set_ylabel("error (7) (deg)")
        ax.grid(axis="y", alpha=0.3)
    for ax in list(axes.flat)[len(frequencies):]:
        ax.set_visible(False)
    fig.suptitle("Tracking error over %d trials: median, 25th-75th percentile box (Fig. 10)"
                 % max(int(r["trial"]) for r in results))
    fig.tight_layout()
    path = os.path.join(plots, "fig10_boxplots.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [path]


def plot_responses(directory, results, plots):
    recorded = [r for r in results if r["response_directory"]]
    paths = []
    for frequency in sorted({float(r["frequency_hz"]) for r in recorded}):
        fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharey=True, squeeze=False)
        for row, (tuning, tuning_label) in enumerate(TUNINGS):
            for column, (variant, variant_label) in enumerate(VARIANTS):
                ax = axes[row][column]
                match = [r for r in recorded if float(r["frequency_hz"]) == frequency
                         and r["tuning"] == tuning and r["variant"] == variant]
                if not match:
                    ax.set_visible(False)
                    continue
                lead_in = float(match[0]["measured_from_s"])
                draw_response(ax, os.path.join(directory, match[0]["response_directory"]), lead_in)
                # The lead-in and the first periods after it: at 5 Hz the whole run is a blur.
                ax.set_xlim(0, min(float(match[0]["measured_to_s"]), lead_in + max(3 / frequency, 3)))
                ax.set_title("%s PID, %s gains: E = %.2f deg" % (
                    variant_label, tuning_label, float(match[0]["error_deg"])), fontsize=9)
        axes[0][0].legend(fontsize=7, loc="lower right")
        number = RESPONSE_FIGURES.get(frequency)
        fig.suptitle("Response of trial 1 at %g Hz%s" % (
            frequency, " (Fig. %d)" % number if number else ""))
        fig.tight_layout()
        name = "fig%d_response_%ghz.png" % (number, frequency) if number else \
            "response_%ghz.png" % frequency
        path = os.path.join(plots, name)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def campaign(args):
    plots = os.path.join(args.directory, "plots")
    os.makedirs(plots, exist_ok=True)
    results = read_rows(os.path.join(args.directory, "results.csv"))
    paths = plot_convergence(args.directory, plots)
    paths += plot_boxes(results, plots)
    paths += plot_responses(args.directory, results, plots)
    for path in paths:
        print(path)


def response(args):
    fig, ax = plt.subplots(figsize=(10, 4))
    draw_response(ax, args.directory)
    ax.set_title(args.title)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    plt.close(fig)
    print(args.output)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    c = commands.add_parser("campaign", help="the campaign's figures")
    c.add_argument("directory")
    c.set_defaults(run=campaign)
    r = commands.add_parser("response", help="reference and angle of one run")
    r.add_argument("directory")
    r.add_argument("output")
    r.add_argument("--title", default="")
    r.set_defaults(run=response)
    args = parser.parse_args()
    try:
        args.run(args)
    except (OSError, KeyError, ValueError) as error:
        sys.exit("plots.py: %s" % error)


if __name__ == "__main__":
    main()
