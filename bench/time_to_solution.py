#!/usr/bin/env python3
"""Compares two coupled borehole runs of the same specimen: a baseline and an accelerated one.

Usage: bench/time_to_solution.py BASELINE_RUN_DIR FAST_RUN_DIR

Each folder is a `thermodem run` output (summary.json, history.csv, section_forces.csv).
Prints a Markdown table: DEM time step, DEM steps per increment (mean, max, and mean before
the first crack), whole-run steps, wall time, the critical borehole temperature, the broken
bonds, and the relative L2 difference of the section forces (Fig. 16) at every increment
before the first crack of either run. docs/performance.md ("Time to solution") shows its
output for the 1 cm and the 5 mm homogeneous borehole.
"""
import csv
import json
import math
import sys
from collections import defaultdict
from pathlib import Path


def load(folder):
    folder = Path(folder)
    try:
        summary = json.loads((folder / "summary.json").read_text())
        with open(folder / "history.csv", newline="") as f:
            history = list(csv.DictReader(f))
        sections = defaultdict(dict)
        with open(folder / "section_forces.csv", newline="") as f:
            for row in csv.DictReader(f):
                sections[int(row["increment"])][round(float(row["x_m"]), 9)] = float(
                    row["normal_force_N"])
    except (OSError, json.JSONDecodeError, KeyError) as error:
        sys.exit(f"{folder}: not a finished borehole run ({error})")
    return summary, history, sections


def steps_per_increment(history):
    steps = [int(r["relax_steps"]) for r in history if int(r["increment"]) > 0]
    return steps


def first_crack_increment(history):
    for r in history:
        if int(r["cracks_tensile"]) + int(r["cracks_shear"]) > 0:
            return int(r["increment"])
    return len(history)


def relative_l2(a, b):
    keys = sorted(set(a) & set(b))
    num = sum((a[k] - b[k]) ** 2 for k in keys)
    den = sum(b[k] ** 2 for k in keys)
    return math.sqrt(num / den) if den > 0 else 0.0


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    (s0, h0, f0), (s1, h1, f1) = load(sys.argv[1]), load(sys.argv[2])
    n0, n1 = steps_per_increment(h0), steps_per_increment(h1)
    c0, c1 = first_crack_increment(h0), first_crack_increment(h1)
    before = min(c0, c1)
    pre0 = [int(r["relax_steps"]) for r in h0 if 0 < int(r["increment"]) < before]
    pre1 = [int(r["relax_steps"]) for r in h1 if 0 < int(r["increment"]) < before]
    errors = [relative_l2(f1[k], f0[k]) for k in range(1, before) if k in f0 and k in f1]

    def row(name, a, b, ratio=True, fmt="{}"):
        r = f"{a / b:.2f}×" if ratio and b else ""
        print(f"| {name} | {fmt.format(a)} | {fmt.format(b)} | {r} |")

    print("| | baseline | accelerated | ratio |")
    print("| --- | ---: | ---: | ---: |")
    row("DEM time step (s)", s0["time_step_s"], s1["time_step_s"], fmt="{:.3g}")
    row("DEM steps per increment, mean", sum(n0) / len(n0), sum(n1) / len(n1), fmt="{:.0f}")
    row(f"  mean before the first crack (increments 1–{before - 1})",
        sum(pre0) / max(1, len(pre0)), sum(pre1) / max(1, len(pre1)), fmt="{:.0f}")
    row("DEM steps per increment, max", max(n0), max(n1))
    row("DEM steps, whole run", s0["dem_steps"], s1["dem_steps"])
    row("wall time (s)", s0["wall_time_s"], s1["wall_time_s"], fmt="{:.0f}")
    row("increments not in equilibrium", s0["increments_not_in_equilibrium"],
        s1["increments_not_in_equilibrium"], ratio=False)
    row("critical borehole temperature (°C)", s0["critical_borehole_temperature_C"],
        s1["critical_borehole_temperature_C"], ratio=False, fmt="{:.1f}")
    row("broken bonds (tensile + shear)", s0["bonds_broken"], s1["bonds_broken"], ratio=False)
    row("first crack at increment", c0, c1, ratio=False)
    if errors:
        print(f"| section forces, relative L2, increments 1–{before - 1} | | "
              f"max {max(errors):.2e}, mean {sum(errors) / len(errors):.2e} | |")


if __name__ == "__main__":
    main()
