#!/usr/bin/env python3
"""Edge cracks of the thermal-shock sweep (examples/thermal_shock): spacing and depth against ΔT.

Usage: python3 -m thermodem.thermal_shock_report SWEEPDIR

Reads the runs of `thermodem sweep examples/thermal_shock/sweep.toml -o SWEEPDIR`
(SWEEPDIR/results.csv, scenarios/NAME.toml, runs/NAME/{summary.json,cracks.csv}) and writes
  SWEEPDIR/edge_cracks.csv   per run: ΔT, crack conduction, broken bonds, edge cracks, their
                             mean spacing and mean and largest depth
  SWEEPDIR/thermal_shock.png edge-crack spacing and depth against ΔT (one line per crack
                             conduction), and the crack maps of every run
Definitions (docs/validation.md, "Thermal shock"):
  - ΔT = the plate's initial temperature − the quenched edge's temperature;
  - the skin: the layer within 1.5 mean grain diameters d of the quenched edge; skin damage =
    broken bonds in it per cm of edge;
  - an edge crack: the broken bonds deeper than the skin, joined when their face midpoints are
    within 1.5 d of one another (transitively), that reach up to the skin (their shallowest
    bond within 3 d of the edge): a crack that runs into the plate from the cracked skin; its
    depth is how far below the edge its deepest broken bond lies, its position the x of its
    shallowest one;
  - spacing: the plate's width divided by the number of edge cracks.
"""

import csv
import json
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from thermodem.borehole_report import read_rows  # noqa: E402

LINK = 1.5  # grain diameters: bonds of one crack
SKIN = 1.5  # grain diameters: the skin below the quenched edge
REACH = 3.0  # grain diameters: an edge crack starts this close to the edge


def clusters(points, link):
    """Groups of points joined transitively by distances <= link (union-find on a grid)."""
    parent = list(range(len(points)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    cells = {}
    for i, (x, y) in enumerate(points):
        cells.setdefault((math.floor(x / link), math.floor(y / link)), []).append(i)
    for (cx, cy), members in cells.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in cells.get((cx + dx, cy + dy), []):
                    for i in members:
                        if i < j and math.dist(points[i], points[j]) <= link:
                            parent[find(i)] = find(j)
    groups = {}
    for i in range(len(points)):
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())


def edge_cracks(points, top, d):
    """The edge cracks (x, depth, bonds) of the crack points below the edge y = top."""
    deep = [p for p in points if top - p[1] > SKIN * d]
    found = []
    for group in clusters(deep, LINK * d):
        ys = [deep[i][1] for i in group]
        if top - max(ys) > REACH * d:
            continue  # a crack inside the plate, not one from the edge
        shallowest = max(group, key=lambda i: deep[i][1])
        found.append({"x_m": deep[shallowest][0], "depth_m": top - min(ys), "bonds": len(group)})
    return sorted(found, key=lambda c: c["x_m"])


def skin_damage(points, top, d, width):
    """Broken bonds within the skin per cm of edge."""
    return sum(1 for p in points if top - p[1] <= SKIN * d) / (100 * width)


class Run:
    def __init__(self, out, row):
        self.name = row["run"]
        self.folder = os.path.join(out, "runs", self.name)
        with open(os.path.join(out, "scenarios", self.name + ".toml"), "rb") as f:
            sc = tomllib.load(f)
        thermal = sc["thermal"]
        self.width = sc["specimen"]["width_m"]
        self.top = sc["specimen"]["height_m"]
        self.delta_t = thermal["initial_temperature_C"] - thermal["boundary"]["top"]["temperature_C"]
        self.conduction = thermal.get("cracks", {}).get("conduction", "gap")
        with open(os.path.join(self.folder, "summary.json")) as f:
            self.summary = json.load(f)
        self.d = self.summary["grain_size"]["mean_m"]
        rows = read_rows(os.path.join(self.folder, "cracks.csv"))
        self.points = [(float(r["x_m"]), float(r["y_m"])) for r in rows]
        self.modes = [r["mode"] for r in rows]
        self.edge = edge_cracks(self.points, self.top, self.d)

    def numbers(self):
        depths = [c["depth_m"] for c in self.edge]
        n = len(self.edge)
        return {"run": self.name, "delta_T_C": self.delta_t, "crack_conduction": self.conduction,
                "broken_bonds": len(self.points),
                "skin_damage_per_cm": skin_damage(self.points, self.top, self.d, self.width),
                "edge_cracks": n,
                "spacing_m": self.width / n if n else float("nan"),
                "mean_depth_m": sum(depths) / n if n else 0.0,
                "max_depth_m": max(depths) if n else 0.0,
                "edge_crack_x_m": " ".join(f"{c['x_m']:.4f}" for c in self.edge),
                "simulated_time_s": self.summary["simulated_time_s"]}


def plot(out, runs):
    modes = sorted({r.conduction for r in runs})
    temps = sorted({r.delta_t for r in runs})
    fig = plt.figure(figsize=(12, 3.2 + 1.6 * len(temps)))
    grid = fig.add_gridspec(1 + len(temps), len(modes) if len(modes) > 1 else 2,
                            height_ratios=[2.2] + [1] * len(temps))
    ax_s = fig.add_subplot(grid[0, 0])
    ax_d = fig.add_subplot(grid[0, 1])
    style = {"gap": ("C0", "o-", "open cracks resist (gap)"),
             "intact": ("C3", "s--", "cracks conduct (intact)")}
    for mode in modes:
        sel = sorted((r for r in runs if r.conduction == mode), key=lambda r: r.delta_t)
        colour, marker, label = style.get(mode, ("k", "^-", mode))
        nums = [r.numbers() for r in sel]
        ax_s.plot([n["delta_T_C"] for n in nums], [1e3 * n["spacing_m"] for n in nums], marker,
                  color=colour, label=label)
        ax_d.plot([n["delta_T_C"] for n in nums], [1e3 * n["mean_depth_m"] for n in nums],
                  marker, color=colour, label=f"{label}: mean")
        ax_d.plot([n["delta_T_C"] for n in nums], [1e3 * n["max_depth_m"] for n in nums], marker,
                  color=colour, alpha=0.45, label=f"{label}: deepest")
    ax_s.set(xlabel="quench ΔT (°C)", ylabel="edge-crack spacing (mm)",
             title="spacing = width / edge cracks")
    ax_d.set(xlabel="quench ΔT (°C)", ylabel="edge-crack depth (mm)", title="depth below the edge")
    for ax in (ax_s, ax_d):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for row, t in enumerate(temps, start=1):
        for col, mode in enumerate(modes):
            run = next((r for r in runs if r.delta_t == t and r.conduction == mode), None)
            if run is None:
                continue
            ax = fig.add_subplot(grid[row, col])
            ax.add_patch(plt.Rectangle((0, 0), run.width * 1e3, run.top * 1e3, fill=False,
                                       color="0.5"))
            for (x, y), m in zip(run.points, run.modes):
                ax.plot(1e3 * x, 1e3 * y, ".", ms=3, color="C3" if m == "tensile" else "C2")
            for c in run.edge:
                ax.plot(1e3 * c["x_m"], 1e3 * run.top, "v", color="k", ms=4)
            ax.set_aspect("equal")
            ax.set(xlim=(0, run.width * 1e3), ylim=(0, run.top * 1e3 * 1.05))
            ax.set_title(f"ΔT = {t:g} °C, {mode}: {len(run.edge)} edge cracks, "
                         f"{len(run.points)} bonds", fontsize=8)
            ax.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "thermal_shock.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: python3 -m thermodem.thermal_shock_report SWEEPDIR")
    out = sys.argv[1]
    results = os.path.join(out, "results.csv")
    if not os.path.isfile(results):
        sys.exit(f"{results}: not found (the folder of `thermodem sweep "
                 "examples/thermal_shock/sweep.toml -o SWEEPDIR`)")
    rows = [r for r in read_rows(results) if r["status"] == "finished"]
    if not rows:
        sys.exit(f"{results}: no finished run")
    runs = [Run(out, r) for r in rows]
    numbers = [r.numbers() for r in sorted(runs, key=lambda r: (r.conduction, r.delta_t))]
    with open(os.path.join(out, "edge_cracks.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(numbers[0]))
        w.writeheader()
        w.writerows(numbers)
    plot(out, runs)
    for n in numbers:
        print(f"ΔT {n['delta_T_C']:5.0f} °C {n['crack_conduction']:6s}: {n['broken_bonds']:4d} "
              f"bonds, skin {n['skin_damage_per_cm']:.2f}/cm, {n['edge_cracks']:2d} edge cracks, spacing {1e3 * n['spacing_m']:.1f} mm, "
              f"depth mean {1e3 * n['mean_depth_m']:.1f} max {1e3 * n['max_depth_m']:.1f} mm")
    print(f"written: {out}/edge_cracks.csv, {out}/thermal_shock.png")


if __name__ == "__main__":
    main()
