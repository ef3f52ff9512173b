#!/usr/bin/python3
"""Plots of a lipmwalk-eval run (its metrics.json and series/*.csv).

Usage: tools/eval_plots.py DIR

Writes, into DIR:
  fig9_com_y_on_the_spot.png  expected (black) vs measured (red) CoM y, 3 s walking on the spot
                              (as Fig. 9 of Graf & Roefer 2011)
  fig10_com_y_push.png        the same +-1.5 s around the largest lateral push that held (Fig. 10)
  speed_per_direction.png     per direction: request vs measured speed, falls marked, the paper's
                              figure as a line
  odometry_paths.png          true path vs odometry of both courses (seed 1)
For a population run (metrics.json "mode": "population", lipmwalk-eval --robots) it writes
instead:
  population_spread.png       per metric: a box plot over the robots with every robot as a dot
                              (nominal black, profiles blue, random robots grey), the bad end
                              marked; robots that fell as red crosses at the worst end
Runs with Debian's python3-matplotlib (/usr/bin/python3).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER = {"forward": 0.31, "backward": 0.22, "sideways": 0.12, "turning": 92.0}


def load_series(path):
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def placeholder(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes)
    ax.set_xticks([])
    ax.set_yticks([])


def com_plot(series, title, path, push_t=None):
    fig, ax = plt.subplots(figsize=(9, 3.5))
    if series:
        t = series["t"]
        ax.plot(t, [1000 * v for v in series["com_expected_y"]], "k-", lw=1.2, label="expected")
        ax.plot(t, [1000 * v for v in series["com_measured_y"]], "r-", lw=1.0, label="measured")
        err = [abs(a - b) for a, b in zip(series["com_expected_y"], series["com_measured_y"])]
        mean = 1000 * sum(err) / len(err)
        if push_t is not None and math.isfinite(push_t):
            ax.axvspan(push_t, push_t + 0.1, color="orange", alpha=0.3, label="push")
        ax.set_title("%s (mean |error| over the plot %.2f mm)" % (title, mean))
        ax.set_xlabel("time [s]")
        ax.set_ylabel("CoM y in the walking frame [mm]")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right")
    else:
        ax.set_title(title)
        placeholder(ax, "no data (no run held)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def speed_plot(metrics, path):
    fig, axs = plt.subplots(1, 4, figsize=(16, 4))
    for ax, name in zip(axs, ["forward", "backward", "sideways", "turning"]):
        ramp = metrics.get("ramps", {}).get(name)
        unit = ramp["unit"] if ramp else ""
        ax.set_title(name)
        if not ramp or not ramp["points"]:
            placeholder(ax, "no points")
            continue
        pts = ramp["points"]
        held = [p for p in pts if p["holds"]]
        fell = [p for p in pts if not p["holds"]]
        top = max(p["request"] for p in pts)
        ax.plot([0, top], [0, top], color="0.7", lw=1, label="measured = request")
        ax.plot([p["request"] for p in pts], [p["engine_request"] for p in pts], ":",
                color="0.4", lw=1, label="after the engine's clip")
        ax.plot([p["request"] for p in held], [p["measured_mean"] for p in held], "o-",
                color="tab:blue", label="held (mean over seeds)")
        fell_y = [p["measured_mean"] if p["measured_mean"] is not None else 0.0 for p in fell]
        ax.plot([p["request"] for p in fell], fell_y, "x", color="tab:red", ms=9, mew=2,
                label="a seed fell")
        ax.axhline(PAPER[name], color="tab:green", ls="--", lw=1, label="paper %g" % PAPER[name])
        if ramp.get("max_measured") is not None:
            ax.axhline(ramp["max_measured"], color="tab:blue", ls=":", lw=1,
                       label="max held %.3g" % ramp["max_measured"])
        ax.set_xlabel("request [%s]" % unit)
        ax.set_ylabel("true mean speed [%s]" % unit)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def odometry_plot(out_dir, path):
    fig, axs = plt.subplots(1, 2, figsize=(11, 5))
    for ax, name in zip(axs, ["straight", "L"]):
        s = load_series(os.path.join(out_dir, "series", "course_%s.csv" % name))
        ax.set_title("course %s (seed 1)" % name)
        if not s:
            placeholder(ax, "no data")
            continue
        ax.plot(s["gt_x"], s["gt_y"], "k-", lw=1, label="true torso")
        ax.plot(s["odom_x"], s["odom_y"], "b--", lw=1.2, label="odometry")
        ax.plot([s["gt_x"][-1]], [s["gt_y"][-1]], "ko")
        ax.plot([s["odom_x"][-1]], [s["odom_y"][-1]], "bo")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(alpha=0.3)
        ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


KIND_COLOR = {"nominal": "black", "profile": "tab:blue", "random": "0.55"}


def population_plot(metrics, path):
    kinds = {r["name"]: r["kind"] for r in metrics.get("robots", [])}
    items = [(k, m) for k, m in metrics.get("metrics", {}).items() if m.get("robots", 0) > 0]
    cols = 4
    rows = max(1, (len(items) + cols - 1) // cols)
    fig, axs = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.9 * rows), squeeze=False)
    for ax in axs.flat[len(items):]:
        ax.axis("off")
    for ax, (key, m) in zip(axs.flat, items):
        per = m.get("per_robot", {})
        fell = set(m.get("fell", []))
        higher = m.get("better") == "higher"
        ok = [(n, v) for n, v in per.items() if v is not None and n not in fell]
        vals = [v for _, v in ok]
        if vals:
            ax.boxplot(vals, vert=False, widths=0.5, showfliers=False)
        for i, (n, v) in enumerate(ok):
            ax.plot(v, 1 + 0.25 * ((i % 5) - 2) / 2, "o", ms=5,
                    color=KIND_COLOR.get(kinds.get(n, "random"), "0.55"))
        if fell:
            finite = vals or [0.0]
            x = 0.0 if higher else max(finite) * 1.15 + 1e-9
            ax.plot([x] * len(fell), [1.3] * len(fell), "x", color="tab:red", ms=9, mew=2,
                    label="fell (%d)" % len(fell))
            ax.legend(fontsize=7, loc="upper right")
        bad = m.get("p10") if higher else m.get("p90")
        if bad is not None:
            ax.axvline(bad, color="tab:orange", ls="--", lw=1)
        ax.set_yticks([])
        title = "%s [%s]" % (m.get("label", key), m.get("unit", ""))
        ax.set_title(title if len(title) < 55 else title[:52] + "...", fontsize=8)
        ax.set_xlabel(("higher is better; dashed: p10" if higher
                       else "lower is better; dashed: p90"), fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3, axis="x")
    fig.suptitle("Simulated population (%d robots; black nominal, blue profiles, grey random)"
                 % len(kinds), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main(argv):
    if len(argv) != 1:
        print(__doc__)
        return 2
    out_dir = argv[0]
    with open(os.path.join(out_dir, "metrics.json")) as f:
        metrics = json.load(f)
    if metrics.get("mode") == "population":
        population_plot(metrics, os.path.join(out_dir, "population_spread.png"))
        return 0
    com_plot(load_series(os.path.join(out_dir, "series", "fig9_on_the_spot.csv")),
             "Walking on the spot: CoM y, expected vs measured",
             os.path.join(out_dir, "fig9_com_y_on_the_spot.png"))
    plots = metrics.get("plots", {})
    impulse = plots.get("fig10_impulse_Ns")
    title = "Lateral push on the spot"
    if impulse is not None:
        title += " of %.2f N s" % impulse
    push_t = plots.get("fig10_push_t_s")
    com_plot(load_series(os.path.join(out_dir, "series", "fig10_push.csv")), title,
             os.path.join(out_dir, "fig10_com_y_push.png"),
             push_t if push_t is not None else None)
    speed_plot(metrics, os.path.join(out_dir, "speed_per_direction.png"))
    odometry_plot(out_dir, os.path.join(out_dir, "odometry_paths.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
