#!/usr/bin/env python3
"""Compare the runs of `thermodem study borehole` with the paper's findings (§4.3, Figs. 14-16).

Usage: borehole_study.py STUDYDIR

Reads STUDYDIR/runs/homogeneous and STUDYDIR/runs/heterogeneous_seed*/ (summary.json,
history.csv, cracks.csv, section_forces.csv, series.pvd with grains_*.vtu) and writes:
  broken_bonds_vs_borehole_temperature.csv   Fig. 15 data: every run's broken bonds (by mode)
                                             after each increment, against the wall temperature
  section_forces_before_cracking.csv         Fig. 16 data: normal force (tension +) of the bonds
                                             across the horizontal section through the centre,
                                             at the last increment before any run cracked
  study.json                                 the numbers below and each finding checked
  report.md                                  the paper's findings beside ours
  fig14_cracks.png, fig15_broken_bonds.png, fig16_section_forces.png, and
  study_sheet.png (all three side by side); snapshots_NAME.png per run (grains coloured by
  mineral with the cracks by mode, and the grain temperature, at each output time).
The definitions (edge fraction, macro-crack, critical temperature) are those of
src/measure/crack_analysis.hpp and docs/validation.md.
"""
import csv
import glob
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from thermodem.figures import read_vtu_cells  # noqa: E402

MINERAL_COLOURS = {"quartz": "#f2f2f2", "feldspar": "#e8b4a0", "mica": "#3a3a3a",
                   "granite": "#c8c8c8"}
FALLBACK_COLOURS = ["#c8c8c8", "#9ecae1", "#fdae6b", "#a1d99b", "#bcbddc"]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_vtu(path):
    """Grain polygons and their cell arrays (material, temperature_C) of a grains_*.vtu."""
    polys, arrays = read_vtu_cells(path)
    material = list(map(int, arrays["material"]))
    temperature = list(map(float, arrays["temperature_C"])) if "temperature_C" in arrays else None
    return polys, material, temperature


class Run:
    def __init__(self, folder):
        self.folder = folder
        self.name = os.path.basename(folder)
        self.summary = json.load(open(os.path.join(folder, "summary.json")))
        self.history = read_rows(os.path.join(folder, "history.csv"))
        self.cracks = read_rows(os.path.join(folder, "cracks.csv"))
        self.section = read_rows(os.path.join(folder, "section_forces.csv"))
        self.bonds = self.summary["bonds"]
        self.temperature = [float(r["borehole_temperature_C"]) for r in self.history]
        self.time = [float(r["time_s"]) for r in self.history]
        self.tensile = [int(float(r["cracks_tensile"])) for r in self.history]
        self.shear = [int(float(r["cracks_shear"])) for r in self.history]
        self.broken = [a + b for a, b in zip(self.tensile, self.shear)]
        self.heterogeneous = self.name.startswith("heterogeneous")
        seed = self.name.rsplit("seed", 1)[-1] if self.heterogeneous else ""
        self.label = f"heterogeneous (seed {seed})" if self.heterogeneous else "homogeneous"
        self.borehole = self.summary["borehole"]

    def first_cracked_increment(self):
        return next((k for k, n in enumerate(self.broken) if n > 0), None)

    def broken_at(self, temperature):
        """Broken bonds at the last increment whose wall temperature is <= temperature."""
        n = 0
        for t, b in zip(self.temperature, self.broken):
            if t <= temperature + 1e-9:
                n = b
        return n

    def section_at(self, increment, column="bond_normal_force_N"):
        """(x, distance from the centre, force) of the section's bonds at an increment; the
        column is the bonds' normal force or that of the contacts between the same grains."""
        return [(float(r["x_m"]), float(r["distance_from_centre_m"]), float(r[column]))
                for r in self.section if int(r["increment"]) == increment]

    def snapshots(self):
        """(thermal time, grains vtu path) of series.pvd."""
        root = ET.parse(os.path.join(self.folder, "series.pvd")).getroot()
        return [(float(d.get("timestep")), os.path.join(self.folder, d.get("file")))
                for d in root.iter("DataSet") if d.get("part") == "0"]

    def increment_at(self, time):
        """The increment whose thermal time is nearest `time`."""
        return min(range(len(self.time)), key=lambda k: abs(self.time[k] - time))

    def wall_temperature_at(self, time):
        return self.temperature[self.increment_at(time)]


# --- Fig. 16 statistics ----------------------------------------------------------------------

def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = 0.5 * (i + j)
        i = j + 1
    return r


def spearman(x, y):
    if len(x) < 3:
        return float("nan")
    rx, ry = ranks(x), ranks(y)
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")


def binned_means(rows, lo, hi, bins):
    width = (hi - lo) / bins
    sums, counts = [0.0] * bins, [0] * bins
    for _, d, f in rows:
        b = min(bins - 1, max(0, int((d - lo) / width)))
        sums[b] += f
        counts[b] += 1
    return [(lo + (b + 0.5) * width, sums[b] / counts[b]) for b in range(bins) if counts[b]]


def section_statistics(run, increment):
    rows = run.section_at(increment)
    radius = run.borehole["radius_m"]
    half = min(run.borehole["half_width_m"])
    near = [f for _, d, f in rows if d <= 3 * radius]
    means = binned_means(rows, radius, half, 6)
    return {
        "increment": increment,
        "borehole_temperature_C": run.temperature[increment],
        "bonds": len(rows),
        "spearman_force_vs_distance": spearman([d for _, d, _ in rows], [f for _, _, f in rows]),
        "binned_mean_force_N": [[d, f] for d, f in means],
        "outer_bin_mean_N": means[-1][1] if means else float("nan"),
        "inner_bin_mean_N": means[0][1] if means else float("nan"),
        "near_borehole_bonds": len(near),
        "near_borehole_mean_force_N": sum(near) / len(near) if near else float("nan"),
        "near_borehole_max_force_N": max(near) if near else float("nan"),
    }


# --- findings ----------------------------------------------------------------------------------

def run_numbers(run):
    s = run.summary
    macro = run.borehole["macro_cracks"]
    return {
        "grains": s["grains"], "bonds": s["bonds"],
        "critical_borehole_temperature_C": s["critical_borehole_temperature_C"],
        "first_crack": s["first_crack"],
        "first_macro_crack": s["first_macro_crack"],
        "macro_cracks": len(macro),
        "second_macro_crack": macro[1] if len(macro) > 1 else None,
        "cracks_tensile": s["cracks_tensile"], "cracks_shear": s["cracks_shear"],
        "cracks_near_wall": run.borehole["cracks_near_wall"],
        "cracks_outside_macro_cracks": run.borehole["cracks_outside_macro_cracks"],
        "final_borehole_temperature_C": run.temperature[-1],
        "relax_steps_mean": s["relax_steps_mean"], "wall_time_s": s["wall_time_s"],
    }


def edge_first(run):
    m = run.summary["first_macro_crack"]
    return bool(m and m["initiation_edge_fraction"] >= 0.8 and m["reaches_borehole"]
                and m["direction"] == "inward")


def second_from_borehole(run):
    macro = run.borehole["macro_cracks"]
    return bool(len(macro) > 1 and macro[1]["initiation_edge_fraction"] < 0.5
                and macro[1]["reaches_outer_edge"])


def common_times(runs):
    """The thermal times after which every run recorded an increment (the base increments;
    adaptive runs add their own halves between them), sorted."""
    times = [t for t in runs[0].time]
    for run in runs[1:]:
        times = [t for t in times if abs(run.time[run.increment_at(t)] - t) <= 1e-6 * max(1.0, t)]
    return times


def findings(homo, hets, section_time, section_stats, times):
    tc_h = homo.summary["critical_borehole_temperature_C"]
    out = []

    def add(key, paper, holds, ours):
        out.append({"finding": key, "paper": paper, "holds": bool(holds), "ours": ours})

    add("edge_first_macro_crack",
        "a macro-crack starts at the outer edge and runs inward to the borehole (Fig. 14)",
        all(edge_first(r) for r in [homo] + hets),
        "; ".join(f"{r.label}: " + describe_macro(r.summary["first_macro_crack"])
                  for r in [homo] + hets))
    add("second_macro_crack_from_borehole",
        "later a second one runs from the borehole to the opposite side (Fig. 14)",
        all(second_from_borehole(r) for r in [homo] + hets),
        "; ".join(f"{r.label}: " + describe_macro(r.borehole["macro_cracks"][1]
                                                  if len(r.borehole["macro_cracks"]) > 1 else None)
                  for r in [homo] + hets))
    add("heterogeneous_critical_temperature_lower",
        "the critical borehole temperature is lower in the heterogeneous specimen (Fig. 15)",
        tc_h is not None and all(r.summary["critical_borehole_temperature_C"] is not None
                                 and r.summary["critical_borehole_temperature_C"] < tc_h
                                 for r in hets),
        f"homogeneous {fmt_t(tc_h)}; " + "; ".join(
            f"{r.label} {fmt_t(r.summary['critical_borehole_temperature_C'])}" for r in hets))
    # From the first critical temperature of any run to the end: never fewer, more at the end.
    start = min([r.summary["critical_borehole_temperature_C"] for r in [homo] + hets
                 if r.summary["critical_borehole_temperature_C"] is not None],
                default=homo.temperature[-1])
    # compared at the thermal times every run recorded (their wall temperatures are the same)
    span = [t for t in times if homo.wall_temperature_at(t) >= start - 1e-9]
    shown = sorted({span[0], span[len(span) // 2], span[-1]}) if span else []

    def broken(run, t):
        return run.broken[run.increment_at(t)]

    add("heterogeneous_more_cracks_at_same_temperature",
        "at the same temperature the heterogeneous specimen has more cracks (Fig. 15)",
        bool(span) and all(broken(r, t) >= broken(homo, t) for r in hets for t in span)
        and all(r.broken[-1] > homo.broken[-1] for r in hets),
        "broken bonds from the first critical temperature on (never fewer, more at the end): "
        + "; ".join(f"at {homo.wall_temperature_at(t):.1f} °C homogeneous {broken(homo, t)}, "
                    + ", ".join(f"seed {r.name.rsplit('seed', 1)[-1]} {broken(r, t)}"
                                for r in hets)
                    for t in shown)
        + "; fewer than homogeneous at " + (", ".join(
            f"{homo.wall_temperature_at(t):.1f} °C (seed {r.name.rsplit('seed', 1)[-1]})"
            for r in hets for t in span if broken(r, t) < broken(homo, t)) or "no increment"))
    add("heterogeneous_more_scattered_cracks",
        "more micro-cracks scattered around the borehole in the heterogeneous specimen (Fig. 14b)",
        all(r.borehole["cracks_near_wall"] > homo.borehole["cracks_near_wall"]
            and r.borehole["cracks_outside_macro_cracks"]
            > homo.borehole["cracks_outside_macro_cracks"] for r in hets),
        "cracks within a fifth of the half-width of the wall / outside macro-cracks: "
        + "; ".join(f"{r.label} {r.borehole['cracks_near_wall']} / "
                    f"{r.borehole['cracks_outside_macro_cracks']}" for r in [homo] + hets))
    add("section_force_grows_with_distance",
        "the bond tensile force along A-A' grows with the distance from the centre (Fig. 16a,b)",
        all(st["spearman_force_vs_distance"] > 0.5 and st["outer_bin_mean_N"] > 0
            and st["outer_bin_mean_N"] > st["inner_bin_mean_N"] for st in section_stats.values()),
        f"at t = {section_time:.6g} s (borehole {homo.wall_temperature_at(section_time):.1f} °C): "
        + "; ".join(
            f"{name}: Spearman {st['spearman_force_vs_distance']:.2f}, mean force inner bin "
            f"{st['inner_bin_mean_N']:.3g} N, outer bin {st['outer_bin_mean_N']:.3g} N"
            for name, st in section_stats.items()))
    h = section_stats[homo.name]
    add("heterogeneous_larger_tension_near_borehole",
        "the tensile force near the borehole is larger in the heterogeneous specimen (Fig. 16c)",
        all(section_stats[r.name]["near_borehole_max_force_N"] > h["near_borehole_max_force_N"]
            for r in hets),
        "largest normal force (tension +) of the section bonds within 3 borehole radii of the "
        "centre: " + "; ".join(f"{name} {st['near_borehole_max_force_N']:.3g} N "
                               f"(mean {st['near_borehole_mean_force_N']:.3g} N)"
                               for name, st in section_stats.items()))
    return out


def fmt_t(t):
    return "none" if t is None else f"{t:.1f} °C"


def describe_macro(m):
    if not m:
        return "none"
    x, y = m["initiation_m"]
    return (f"starts at ({100 * x:.1f}, {100 * y:.1f}) cm, edge fraction "
            f"{m['initiation_edge_fraction']:.2f}, {fmt_t(m['initiation_borehole_temperature_C'])}, "
            f"{m['cracks']} cracks, runs {m['direction']}"
            f"{', reaches the borehole' if m['reaches_borehole'] else ''}"
            f"{', reaches the outer edge' if m['reaches_outer_edge'] else ''}")


# --- figures -------------------------------------------------------------------------------------

def colours_of(run):
    names = [m["name"] for m in run.summary["materials"]]
    return [MINERAL_COLOURS.get(n, FALLBACK_COLOURS[i % len(FALLBACK_COLOURS)])
            for i, n in enumerate(names)], names


def draw_cracks(ax, run, time):
    """The cracks of the increments up to the one at `time` (series.pvd rounds its times)."""
    last = run.increment_at(time)
    for mode, colour in (("tensile", "tab:red"), ("shear", "tab:blue")):
        pts = [(float(c["x_m"]), float(c["y_m"])) for c in run.cracks
               if c["mode"] == mode and run.increment_at(float(c["time_s"])) <= last]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", color=colour, ms=3,
                    label=f"{mode} ({len(pts)})")


def draw_minerals(ax, run, vtu, time):
    polys, material, _ = read_vtu(vtu)
    colours, names = colours_of(run)
    ax.add_collection(PolyCollection(polys, facecolors=[colours[m] for m in material],
                                     edgecolor="0.55", linewidth=0.15))
    draw_cracks(ax, run, time)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"{run.label}\nborehole {run.wall_temperature_at(time):.0f} °C", fontsize=9)


def draw_temperature(ax, run, vtu, time, fig):
    polys, _, temperature = read_vtu(vtu)
    pc = PolyCollection(polys, array=temperature, cmap="inferno", edgecolor="none")
    ax.add_collection(pc)
    draw_cracks(ax, run, time)
    fig.colorbar(pc, ax=ax, fraction=0.046, label="grain temperature (°C)")
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"temperature, borehole {run.wall_temperature_at(time):.0f} °C", fontsize=9)


def plot_snapshots(run, out):
    snaps = [s for s in run.snapshots() if s[0] > 0]
    if not snaps:
        return
    fig, axes = plt.subplots(2, len(snaps), figsize=(3.2 * len(snaps), 6.6), squeeze=False)
    for j, (t, vtu) in enumerate(snaps):
        draw_minerals(axes[0][j], run, vtu, t)
        draw_temperature(axes[1][j], run, vtu, t, fig)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in colours_of(run)[0]]
    fig.legend(handles + [plt.Line2D([], [], ls="", marker=".", color="tab:red"),
                          plt.Line2D([], [], ls="", marker=".", color="tab:blue")],
               colours_of(run)[1] + ["tensile crack", "shear crack"], loc="lower center",
               ncol=6, fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(os.path.join(out, f"snapshots_{run.name}.png"), dpi=130)
    plt.close(fig)


def draw_fig14(axes, runs, fig):
    """Crack patterns of the homogeneous and the first heterogeneous run at their last
    two output times."""
    for i, run in enumerate(runs[:2]):
        snaps = [s for s in run.snapshots() if s[0] > 0][-2:]
        for j, (t, vtu) in enumerate(snaps):
            draw_minerals(axes[i][j], run, vtu, t)


def draw_fig15(ax, runs):
    for run in runs:
        style = "k-" if not run.heterogeneous else "-"
        ax.plot(run.temperature, run.broken, style, lw=1.5, label=run.label)
        tc = run.summary["critical_borehole_temperature_C"]
        if tc is not None:
            ax.axvline(tc, color=ax.lines[-1].get_color(), lw=0.6, ls="--")
    ax.set(xlabel="borehole wall temperature (°C)", ylabel="broken bonds",
           title="Fig. 15: micro-cracks vs borehole temperature\n(dashed: critical temperature)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def draw_fig16(ax, runs, time, near_only=False):
    for run in runs:
        increment = run.increment_at(time)
        rows = run.section_at(increment)
        radius = run.borehole["radius_m"]
        if near_only:
            rows = [r for r in rows if r[1] <= 3 * radius]
        contacts = run.section_at(increment, "contact_normal_force_N")
        if near_only:
            contacts = [r for r in contacts if r[1] <= 3 * radius]
        marker = "o" if not run.heterogeneous else "."
        line, = ax.plot([100 * d for _, d, _ in rows], [f / 1e3 for _, _, f in rows], marker,
                        ms=3, alpha=0.7, label=f"{run.label}: bonds")
        pushing = [(d, f) for _, d, f in contacts if f != 0.0]
        ax.plot([100 * d for d, _ in pushing], [f / 1e3 for _, f in pushing], "x", ms=3,
                alpha=0.7, color=line.get_color(), label=f"{run.label}: contacts")
    t = runs[0].wall_temperature_at(time)
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set(xlabel="distance from the borehole centre (cm)",
           ylabel="normal force across A-A' (kN, tension +)",
           title=(f"Fig. 16{'c: near the borehole' if near_only else ': section A-A'}'"
                  f"\nborehole {t:.0f} °C, before cracking"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def plot_figures(out, runs, time):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    draw_fig15(ax, runs)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig15_broken_bonds.png"), dpi=150)
    plt.close(fig)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    draw_fig16(a, runs, time)
    draw_fig16(b, runs, time, near_only=True)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig16_section_forces.png"), dpi=150)
    plt.close(fig)
    fig, axes = plt.subplots(2, 2, figsize=(8, 8.4), squeeze=False)
    draw_fig14(axes, runs, fig)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig14_cracks.png"), dpi=150)
    plt.close(fig)
    # the sheet: Fig. 14 (2 x 2) beside Figs. 15 and 16
    fig = plt.figure(figsize=(16, 8.4))
    grid = fig.add_gridspec(2, 4)
    draw_fig14([[fig.add_subplot(grid[i, j]) for j in range(2)] for i in range(2)], runs, fig)
    draw_fig15(fig.add_subplot(grid[0, 2:]), runs)
    draw_fig16(fig.add_subplot(grid[1, 2]), runs, time)
    draw_fig16(fig.add_subplot(grid[1, 3]), runs, time, near_only=True)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "study_sheet.png"), dpi=130)
    plt.close(fig)


# --- files ---------------------------------------------------------------------------------------

def write_csvs(out, runs, time):
    with open(os.path.join(out, "broken_bonds_vs_borehole_temperature.csv"), "w") as f:
        f.write("run,increment,time_s,borehole_temperature_C,broken_bonds,cracks_tensile,"
                "cracks_shear,bonds\n")
        for run in runs:
            for k, (t, T) in enumerate(zip(run.time, run.temperature)):
                f.write(f"{run.name},{k},{t},{T},{run.broken[k]},{run.tensile[k]},"
                        f"{run.shear[k]},{run.bonds}\n")
    with open(os.path.join(out, "section_forces_before_cracking.csv"), "w") as f:
        f.write("run,increment,borehole_temperature_C,x_m,distance_from_centre_m,"
                "bond_normal_force_N,contact_normal_force_N\n")
        for run in runs:
            k = run.increment_at(time)
            contacts = run.section_at(k, "contact_normal_force_N")
            for (x, d, force), (_, _, contact) in zip(run.section_at(k), contacts):
                f.write(f"{run.name},{k},{run.temperature[k]},{x},{d},{force},{contact}\n")


def write_report(out, runs, result):
    lines = ["# Thermal gradient cracking around a heated borehole: homogeneous vs heterogeneous",
             "",
             "Written by `thermodem study borehole` (python -m thermodem.borehole_report); the paper is",
             "*A new thermo-mechanical coupled DEM model with non-spherical grains for thermally",
             "induced damage of rocks* (J. Mech. Phys. Solids, 2018), §4.3, Figs. 14-16.",
             "Definitions: docs/validation.md.",
             "", "## Runs", "",
             "| run | grains | critical T (°C) | first crack: edge fraction, T (°C) | macro-cracks |"
             " cracks tensile / shear | near wall | outside macro | wall time (s) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for run in runs:
        n = result["runs"][run.name]
        fc = n["first_crack"] or {}
        lines.append(
            f"| {run.label} | {n['grains']} | {fmt_t(n['critical_borehole_temperature_C'])} | "
            f"{fc.get('edge_fraction', float('nan')):.2f}, {fmt_t(fc.get('borehole_temperature_C'))} | "
            f"{n['macro_cracks']} | {n['cracks_tensile']} / {n['cracks_shear']} | "
            f"{n['cracks_near_wall']} | {n['cracks_outside_macro_cracks']} | {n['wall_time_s']:.0f} |")
    lines += ["", "## The paper's findings and ours", ""]
    for f in result["findings"]:
        lines += [f"- **{'holds' if f['holds'] else 'does not hold'}**: {f['paper']}.",
                  f"  Ours: {f['ours']}."]
    lines += ["", "Figures: `study_sheet.png` (Figs. 14-16 side by side), `fig14_cracks.png`,",
              "`fig15_broken_bonds.png`, `fig16_section_forces.png`, `snapshots_*.png`.", ""]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: borehole_study.py STUDYDIR")
    out = sys.argv[1]
    homo_dir = os.path.join(out, "runs", "homogeneous")
    het_dirs = sorted((d for d in glob.glob(os.path.join(out, "runs", "heterogeneous_seed*"))
                       if os.path.isdir(d)), key=lambda d: int(d.rsplit("seed", 1)[-1]))
    if not os.path.isdir(homo_dir) or not het_dirs:
        sys.exit(f"{out}/runs: needs homogeneous/ and heterogeneous_seedN/ run folders")
    homo = Run(homo_dir)
    hets = [Run(d) for d in het_dirs]
    runs = [homo] + hets
    times = common_times(runs)
    if not times:
        sys.exit(f"{out}: the runs share no thermal time; the study compares runs of the same "
                 "heating schedule")
    # "before cracking": the last time all runs reached before the first crack of any of them
    first = [r.time[k] for r in runs if (k := r.first_cracked_increment()) is not None]
    before = [t for t in times if not first or t < min(first) - 1e-9] or [times[0]]
    section_time = before[-1]
    stats = {r.name: section_statistics(r, r.increment_at(section_time)) for r in runs}
    result = {"runs": {r.name: run_numbers(r) for r in runs},
              "section_before_cracking": stats,
              "findings": findings(homo, hets, section_time, stats, times)}
    result["all_findings_hold"] = all(f["holds"] for f in result["findings"])
    write_csvs(out, runs, section_time)
    with open(os.path.join(out, "study.json"), "w") as f:
        json.dump(result, f, indent=2)
    write_report(out, runs, result)
    plot_figures(out, runs, section_time)
    for run in runs:
        plot_snapshots(run, out)
    print(f"study written to {out}: report.md, study.json, study_sheet.png")


if __name__ == "__main__":
    main()
