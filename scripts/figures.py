#!/usr/bin/python3
"""The paper's figures from the experiment tutorials' CSV files, drawn with matplotlib (Debian's python3-matplotlib).

    scripts/figures.py [--ivb DIR] [--ivc DIR] [--ivd DIR] [--format svg|png|both]

--ivb: tutorial 07's output folder (ivb_summary.csv)            -> fig3d.*   success per scenario and initialization
--ivc: tutorial 06's output folder (ivc_summary.csv, *_start0.csv) -> fig4_open_door.*, fig4_open_drawer.*
       (Fig. 4a-d and 4i-l: success, base effort, arm effort, planning time per method) and fig6_open_door.*
       (joint positions and velocities of every method on the first door start)
--ivd: tutorial 08's output folder (ivd_summary.csv)            -> fig5b.*   the six household tasks

Success rates are drawn with their 95 % Wilson intervals (computed by vkc/io/trials.hpp, read from the summary
CSV); efforts and times with mean +- one standard deviation. Each figure is written beside its CSV files.
The statistics are the C++ program's: this script only draws.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"VKC": "#1f77b4", "VKC+pull": "#9467bd", "B1": "#d62728", "B2": "#2ca02c",
           "stationary": "#d62728", "interpolated": "#2ca02c", "astar": "#1f77b4"}


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"figures.py: {path} holds no rows")
    return rows


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def save(fig, folder, stem, formats):
    for ext in formats:
        path = os.path.join(folder, f"{stem}.{ext}")
        fig.savefig(path, dpi=110, bbox_inches="tight")
        print(f"wrote {path}")
    plt.close(fig)


def rate_bars(ax, groups, methods, summary, title):
    """Grouped bars of success rate (%) with Wilson error bars: one group per condition, one bar per method."""
    width = 0.8 / max(1, len(methods))
    for j, m in enumerate(methods):
        xs, ys, lo, hi = [], [], [], []
        for i, g in enumerate(groups):
            r = summary.get((g, m))
            if r is None:
                continue
            rate = 100 * number(r["rate"])
            xs.append(i + (j - (len(methods) - 1) / 2) * width)
            ys.append(rate)
            lo.append(rate - 100 * number(r["rate_low"]))
            hi.append(100 * number(r["rate_high"]) - rate)
        ax.bar(xs, ys, width, yerr=[lo, hi], capsize=3, color=COLOURS.get(m, None), label=m)
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(groups)
    ax.set_ylim(0, 105)
    ax.set_ylabel("success rate (%)")
    ax.set_title(title)
    ax.legend(fontsize=8)


def fig3d(folder, formats):
    rows = read_rows(os.path.join(folder, "ivb_summary.csv"))
    summary = {(r["condition"], r["method"]): r for r in rows}
    groups = sorted({r["condition"] for r in rows})
    methods = [m for m in ("stationary", "interpolated", "astar") if any(r["method"] == m for r in rows)]
    n = max(int(r["trials"]) for r in rows)
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    rate_bars(ax, groups, methods, summary,
              f"Fig. 3d: success by initialization (stick to cube, {n} starts, 95 % Wilson intervals)")
    ax.set_xlabel("scenario")
    save(fig, folder, "fig3d", formats)


def fig4(folder, formats):
    rows = read_rows(os.path.join(folder, "ivc_summary.csv"))
    summary = {(r["condition"], r["method"]): r for r in rows}
    order = ["VKC", "VKC+pull", "B1", "B2"]
    for task, letters in (("open_door", "a-d"), ("open_drawer", "i-l")):
        methods = [m for m in order if (task, m) in summary]
        if not methods:
            continue
        n = max(int(summary[(task, m)]["trials"]) for m in methods)
        fig, axes = plt.subplots(1, 4, figsize=(13, 3.4))
        fig.suptitle(f"Fig. 4{letters[0]}-{letters[2]}: {task}, {n} starts per method "
                     "(rates: 95 % Wilson intervals; efforts and time: mean +- sd)")
        x = range(len(methods))
        colours = [COLOURS[m] for m in methods]
        rate = [100 * number(summary[(task, m)]["rate"]) for m in methods]
        err = [[r - 100 * number(summary[(task, m)]["rate_low"]) for r, m in zip(rate, methods)],
               [100 * number(summary[(task, m)]["rate_high"]) - r for r, m in zip(rate, methods)]]
        axes[0].bar(x, rate, yerr=err, capsize=3, color=colours)
        axes[0].set_ylim(0, 105)
        axes[0].set_ylabel("success rate (%)")
        axes[0].set_title("success")
        for ax, (key, label, title) in zip(axes[1:], (("base_effort", "base effort (m)", "base effort (successes)"),
                                                      ("arm_effort", "arm effort (rad)", "arm effort (successes)"),
                                                      ("planning_time", "planning time (s)", "planning time (all)"))):
            mean = [number(summary[(task, m)][f"{key}_mean"]) for m in methods]
            sd = [number(summary[(task, m)][f"{key}_sd"]) for m in methods]
            ax.bar(x, [0 if math.isnan(v) else v for v in mean], yerr=[0 if math.isnan(v) else v for v in sd],
                   capsize=3, color=colours)
            for i, v in enumerate(mean):
                if math.isnan(v):
                    ax.text(i, 0, "no success", ha="center", va="bottom", fontsize=7, rotation=90)
            ax.set_ylabel(label)
            ax.set_title(title)
        for ax in axes:
            ax.set_xticks(list(x))
            ax.set_xticklabels(methods)
            ax.set_xlabel("method")
        fig.tight_layout()
        save(fig, folder, f"fig4_{task}", formats)


def fig6(folder, formats):
    methods = []
    for m in ("VKC", "VKC+pull", "B1", "B2"):
        path = os.path.join(folder, f"open_door_{m.replace('+', '_')}_start0.csv")
        if os.path.exists(path):
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
            if len(rows) > 1:
                methods.append((m, rows[0][1:], [[number(v) for v in r[1:]] for r in rows[1:]]))
    if not methods:
        return
    fig, axes = plt.subplots(2, len(methods), figsize=(4 * len(methods), 6), sharex=True, squeeze=False)
    colours = plt.get_cmap("tab20").colors  # one colour per joint (up to 20)
    fig.suptitle("Fig. 6: joint positions and per-step velocities on the first door start")
    for j, (m, names, traj) in enumerate(methods):
        steps = range(len(traj))
        for c, name in enumerate(names):
            q = [row[c] for row in traj]
            dq = [0.0] + [b - a for a, b in zip(q, q[1:])]
            axes[0][j].plot(steps, q, label=name, linewidth=1, color=colours[c % 20])
            axes[1][j].plot(steps, dq, label=name, linewidth=1, color=colours[c % 20])
        axes[0][j].set_title(m)
        axes[0][j].set_ylabel("position (m or rad)")
        axes[1][j].set_ylabel("velocity (m or rad per step)")
        axes[1][j].set_xlabel("waypoint")
    axes[0][-1].legend(fontsize=6, loc="center left", bbox_to_anchor=(1.02, 0.0))
    fig.tight_layout()
    save(fig, folder, "fig6_open_door", formats)


def fig5b(folder, formats):
    rows = read_rows(os.path.join(folder, "ivd_summary.csv"))
    summary = {(r["condition"], r["method"]): r for r in rows}
    order = ["pick_place", "open_narrow_door", "open_low_drawer", "pull_dishwasher_rack", "open_fridge",
             "open_cabinet"]
    groups = [t for t in order if any(r["condition"] == t for r in rows)]
    methods = [m for m in ("VKC", "VKC+pull", "B1", "B2") if any(r["method"] == m for r in rows)]
    n = max(int(r["trials"]) for r in rows)
    fig, axes = plt.subplots(1, 2, figsize=(13, 3.8))
    rate_bars(axes[0], groups, methods, summary, f"Fig. 5b: household tasks, success ({n} starts per task)")
    width = 0.8 / max(1, len(methods))
    for j, m in enumerate(methods):
        xs = [i + (j - (len(methods) - 1) / 2) * width for i in range(len(groups))]
        mean = [number(summary[(g, m)]["planning_time_mean"]) if (g, m) in summary else 0 for g in groups]
        sd = [number(summary[(g, m)]["planning_time_sd"]) if (g, m) in summary else 0 for g in groups]
        axes[1].bar(xs, mean, width, yerr=sd, capsize=3, color=COLOURS[m], label=m)
    axes[1].set_xticks(range(len(groups)))
    axes[1].set_xticklabels(groups)
    axes[1].set_ylabel("planning time (s)")
    axes[1].set_title("planning time, mean +- sd over all trials")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.tick_params(axis="x", labelrotation=25, labelsize=8)
        ax.set_xlabel("task")
    fig.tight_layout()
    save(fig, folder, "fig5b", formats)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ivb", help="tutorial 07's output folder")
    p.add_argument("--ivc", help="tutorial 06's output folder")
    p.add_argument("--ivd", help="tutorial 08's output folder")
    p.add_argument("--format", choices=("svg", "png", "both"), default="svg")
    a = p.parse_args()
    formats = ["svg", "png"] if a.format == "both" else [a.format]
    if not (a.ivb or a.ivc or a.ivd):
        p.error("give at least one of --ivb, --ivc, --ivd")
    for folder, draw in ((a.ivb, [fig3d]), (a.ivc, [fig4, fig6]), (a.ivd, [fig5b])):
        if folder is None:
            continue
        if not os.path.isdir(folder):
            sys.exit(f"figures.py: '{folder}' is not a folder (run the tutorial first)")
        for d in draw:
            d(folder, formats)


if __name__ == "__main__":
    main()
