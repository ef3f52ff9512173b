#!/usr/bin/env python3
"""Issue 10's physics-step convergence matrix for the robots with gear play (doc/simulator.md,
"Robots with play at 50x real time"): the profiles worn, new, weak_knees and the random robot 7
(spread 1.0), each walking forward 0.30 m/s, sideways 0.10 m/s and turning 1.0 rad/s, closed loop,
noise on, 12 s (stand 1 s, then the request), seeds 1..N, at a physics step h and at h / 4. The
speed is summary.json's gt_mean_velocity (the commanded part, from 1 s; acceleration included);
a cell is the difference of the two seed means in percent of the finer step's mean, with the
standard deviation of the finer step's seeds and the standard error of the difference
(sqrt(s_h^2 / N + s_q^2 / N), in percent). The criterion is |difference| <= 1.5 %.

Usage: tools/step_convergence.py --sim build/bin/lipmwalk-sim --out DIR --step-ms 2 --seeds 8
Runs are kept in DIR (one folder per run) and reused when present, so a second call with more
seeds runs only the new ones. Set LIPMWALK_CONFIG_DIR to a copy of config/ if the simulator is
not installed (and do not edit config/ while it runs)."""
import argparse
import itertools
import json
import os
import statistics as st
import subprocess
from concurrent.futures import ThreadPoolExecutor

ROBOTS = {
    "worn": "{profile: worn}",
    "new": "{profile: new}",
    "weak_knees": "{profile: weak_knees}",
    "random:7": "{random: {seed: 7, spread: 1.0}}",
}
# request, and which component of gt_mean_velocity (x, y, theta) it is measured on
REQUESTS = {
    "forward 0.30 m/s": ("vx: 0.30, vy: 0.0, vtheta: 0.0", 0),
    "sideways 0.10 m/s": ("vx: 0.0, vy: 0.10, vtheta: 0.0", 1),
    "turning 1.0 rad/s": ("vx: 0.0, vy: 0.0, vtheta: 1.0", 2),
}


def run(args, cell):
    robot, request, step_ms, seed = cell
    name = f"{robot.replace(':', '')}_{request.split()[0]}_{step_ms:g}ms_seed{seed}"
    out = os.path.join(args.out, name)
    if not os.path.exists(os.path.join(out, "summary.json")):
        os.makedirs(args.out, exist_ok=True)
        path = out + ".yaml"
        with open(path, "w") as f:
            f.write(f"""robot: nao_v6
duration_s: 12
seed: {seed}
noise: default
closed_loop: true
physics_dt_s: {step_ms / 1000.0}
robot_variation: {ROBOTS[robot]}
commands:
  - {{t: 0, mode: stand}}
  - {{t: 1, mode: speed, {REQUESTS[request][0]}}}
""")
        subprocess.run([args.sim, path, "--out", out, "--no-timing"], check=True,
                       stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return cell, s["gt_mean_velocity"][REQUESTS[request][1]], bool(s.get("fell", False))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sim", required=True, help="the lipmwalk-sim binary")
    p.add_argument("--out", required=True, help="folder for the runs")
    p.add_argument("--step-ms", type=float, required=True, help="the coarse step h [ms]")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--jobs", type=int, default=1)
    args = p.parse_args()
    h, q = args.step_ms, args.step_ms / 4.0
    seeds = range(1, args.seeds + 1)
    cells = list(itertools.product(ROBOTS, REQUESTS, [h, q], seeds))
    with ThreadPoolExecutor(args.jobs) as ex:
        results = {c: (v, fell) for c, v, fell in ex.map(lambda c: run(args, c), cells)}
    beyond, total = 0, 0.0
    print(f"| {h:g} ms / {q:g} ms, seeds 1-{args.seeds} | " + " | ".join(REQUESTS) + " |")
    print("|---" * (len(REQUESTS) + 1) + "|")
    for robot in ROBOTS:
        row = []
        for request in REQUESTS:
            a = [results[(robot, request, h, s)][0] for s in seeds]
            b = [results[(robot, request, q, s)][0] for s in seeds]
            falls = sum(results[(robot, request, d, s)][1] for d in (h, q) for s in seeds)
            ma, mb = st.mean(a), st.mean(b)
            diff = 100.0 * (ma - mb) / mb
            sa = st.stdev(a) if len(a) > 1 else 0.0
            sb = st.stdev(b) if len(b) > 1 else 0.0
            se = 100.0 * ((sa**2 + sb**2) / len(a)) ** 0.5 / abs(mb)
            beyond += abs(diff) > 1.5
            total += abs(diff)
            row.append(f"{diff:+.2f} % ({ma:.4f} / {mb:.4f}; sd {sb:.4f}; se {se:.2f} %)" +
                       (f", {falls} falls" if falls else ""))
        print(f"| {robot} | " + " | ".join(row) + " |")
    n = len(ROBOTS) * len(REQUESTS)
    print(f"cells beyond 1.5 %: {beyond} of {n}; mean |difference| {total / n:.2f} %")


if __name__ == "__main__":
    main()
