#!/usr/bin/env python3
"""Two borehole studies, with heat across open cracks and without: what the crack gap changes.

Usage: python3 -m thermodem.crack_heat_comparison GAP_STUDY INTACT_STUDY OUTDIR

GAP_STUDY and INTACT_STUDY are folders of `thermodem study borehole` of the same scenarios,
with [thermal.cracks] conduction = "gap" and "intact". For every run both have (homogeneous,
heterogeneous_seedN) it compares the summaries (critical borehole temperature, broken bonds,
first macro-crack) and the final lattice temperatures, and writes to OUTDIR:
  comparison.csv   one row per run and model, and the temperature differences
  comparison.md    the same as a table; the temperature step across the first macro-crack is
                   the largest difference between points a lattice spacing either side on the
                   circle through its middle, within ±15° of its direction
  crack_heat.png   per run: T_gap − T_intact on the lattice at the end with the gap run's
                   cracks, and the temperature around the circle (centred on the borehole)
                   through the middle of the first macro-crack, both models
"""

import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thermodem.borehole_report import read_rows  # noqa: E402
from thermodem.figures import read_vti_grid  # noqa: E402


def last_vti(run):
    files = [d.get("file") for d in ET.parse(os.path.join(run, "series.pvd")).getroot().iter("DataSet")
             if d.get("file", "").endswith(".vti")]
    if not files:
        sys.exit(f"{run}/series.pvd lists no lattice snapshot (.vti)")
    return os.path.join(run, files[-1])


def lattice(run):
    """Cell-centre coordinates and temperatures (NaN in void cells) of the last snapshot."""
    x, y, t = read_vti_grid(last_vti(run))
    return np.asarray(x), np.asarray(y), np.asarray(t, dtype=float)


def cracks(run):
    return [(float(r["x_m"]), float(r["y_m"])) for r in read_rows(os.path.join(run, "cracks.csv"))]


def summary_numbers(run):
    with open(os.path.join(run, "summary.json")) as f:
        s = json.load(f)
    m = s.get("first_macro_crack") or {}
    return {"critical_T_C": s.get("critical_borehole_temperature_C"),
            "broken_bonds": s["bonds_broken"],
            "tensile": s["cracks_tensile"], "shear": s["cracks_shear"],
            "macro_cracks": len(s["borehole"]["macro_cracks"]),
            "first_macro_edge_fraction": m.get("initiation_edge_fraction"),
            "first_macro_bonds": m.get("cracks"),
            "first_macro_reaches_borehole": m.get("reaches_borehole"),
            "centre": s["borehole"]["centre_m"], "bore_radius": s["borehole"]["radius_m"],
            "macro": m}


def circle_profile(x, y, t, centre, radius, samples=720):
    """T (bilinear between cell centres) around the circle; angles in degrees."""
    angles = np.linspace(-180.0, 180.0, samples, endpoint=False)
    xs = centre[0] + radius * np.cos(np.radians(angles))
    ys = centre[1] + radius * np.sin(np.radians(angles))
    h = x[1] - x[0]
    fi = np.clip((xs - x[0]) / h, 0, len(x) - 1.001)
    fj = np.clip((ys - y[0]) / h, 0, len(y) - 1.001)
    i0, j0 = fi.astype(int), fj.astype(int)
    a, b = fi - i0, fj - j0
    v = ((1 - a) * (1 - b) * t[j0, i0] + a * (1 - b) * t[j0, i0 + 1] +
         (1 - a) * b * t[j0 + 1, i0] + a * b * t[j0 + 1, i0 + 1])
    return angles, v


def macro_middle(centre, bore_radius, macro):
    """Radius and angle (°) of the middle of the first macro-crack: half-way between its
    initiation point and the borehole wall, on the line to the centre."""
    if not macro:
        return None
    ix, iy = macro["initiation_m"]
    radius = 0.5 * (math.hypot(ix - centre[0], iy - centre[1]) + bore_radius)
    return radius, math.degrees(math.atan2(iy - centre[1], ix - centre[0]))


def jump_across_macro(x, y, t, centre, mid, window=15.0):
    """The largest temperature step (K) between points one lattice spacing either side of each
    other around the circle through the macro-crack's middle, within ±window° of its
    direction: the jump across the crack (and twice a spacing's worth of the gradient)."""
    if not mid:
        return None
    radius, angle = mid
    a, v = circle_profile(x, y, t, centre, radius, samples=int(round(360 / 0.25)))
    near = np.abs(((a - angle + 180) % 360) - 180) <= window
    k = max(1, int(round(math.degrees((x[1] - x[0]) / radius) / 0.25)))
    jumps = np.abs(np.roll(v, -k) - np.roll(v, k))
    return float(np.nanmax(jumps[near]))


def compare(name, gap_run, intact_run):
    g, i = summary_numbers(gap_run), summary_numbers(intact_run)
    xg, yg, tg = lattice(gap_run)
    _, _, ti = lattice(intact_run)
    if tg.shape != ti.shape:
        sys.exit(f"{name}: the two runs' lattices differ ({tg.shape} against {ti.shape})")
    diff = tg - ti
    finite = np.isfinite(diff)
    k = np.nanargmax(np.abs(np.where(finite, diff, 0.0)))
    jj, ii = np.unravel_index(k, diff.shape)
    mid = macro_middle(g["centre"], g["bore_radius"], g["macro"])
    row = {"run": name, "max_abs_dT_K": float(np.abs(diff[finite]).max()),
           "max_abs_dT_at_m": (float(xg[ii]), float(yg[jj])),
           "mean_abs_dT_K": float(np.abs(diff[finite]).mean()),
           "macro_radius_m": mid[0] if mid else None,
           "jump_gap_K": jump_across_macro(xg, yg, tg, g["centre"], mid),
           "jump_intact_K": jump_across_macro(xg, yg, ti, g["centre"], mid)}
    return g, i, row, (xg, yg, tg, ti, diff)


def fmt_jump(value):
    return "—" if value is None else f"{value:.2f}"


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: python3 -m thermodem.crack_heat_comparison GAP_STUDY INTACT_STUDY OUTDIR")
    gap_dir, intact_dir, out = sys.argv[1:]
    names = sorted(n for n in os.listdir(os.path.join(gap_dir, "runs"))
                   if os.path.isfile(os.path.join(gap_dir, "runs", n, "summary.json")) and
                   os.path.isfile(os.path.join(intact_dir, "runs", n, "summary.json")))
    if not names:
        sys.exit(f"{gap_dir}/runs and {intact_dir}/runs have no finished run in common")
    os.makedirs(out, exist_ok=True)
    rows, panels = [], []
    for name in names:
        gap_run = os.path.join(gap_dir, "runs", name)
        intact_run = os.path.join(intact_dir, "runs", name)
        g, i, d, fields = compare(name, gap_run, intact_run)
        rows.append((name, g, i, d))
        panels.append((name, g, i, fields, cracks(gap_run)))
    keys = ["critical_T_C", "broken_bonds", "tensile", "shear", "macro_cracks",
            "first_macro_edge_fraction", "first_macro_bonds", "first_macro_reaches_borehole"]
    with open(os.path.join(out, "comparison.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "conduction"] + keys + ["max_abs_dT_K", "max_abs_dT_x_m",
                                                   "max_abs_dT_y_m", "mean_abs_dT_K",
                                                   "jump_across_macro_crack_K"])
        for name, g, i, d in rows:
            for mode, s in (("gap", g), ("intact", i)):
                w.writerow([name, mode] + [s[k] for k in keys] +
                           ([d["max_abs_dT_K"], *d["max_abs_dT_at_m"], d["mean_abs_dT_K"]]
                            if mode == "gap" else ["", "", "", ""]) +
                           [d["jump_gap_K"] if mode == "gap" else d["jump_intact_K"]])
    with open(os.path.join(out, "comparison.md"), "w") as f:
        f.write("| run | critical T (°C), gap / intact | broken bonds at the end, gap / intact | "
                "first macro-crack: edge fraction, bonds, gap / intact | largest |T_gap − T_intact| "
                "at the end (K), where (m) | mean (K) | temperature step across the macro-crack "
                "at mid-length (K), gap / intact |\n")
        f.write("| --- | --- | --- | --- | --- | ---: | --- |\n")
        for name, g, i, d in rows:
            def macro(s):
                if s["first_macro_edge_fraction"] is None:
                    return "none"
                return f"{s['first_macro_edge_fraction']:.2f}, {s['first_macro_bonds']}"
            crit = " / ".join("—" if s["critical_T_C"] is None else f"{s['critical_T_C']:.1f}"
                              for s in (g, i))
            f.write(f"| {name} | {crit} | {g['broken_bonds']} / {i['broken_bonds']} | "
                    f"{macro(g)} / {macro(i)} | "
                    f"{d['max_abs_dT_K']:.3f} at ({d['max_abs_dT_at_m'][0]:.3f}, "
                    f"{d['max_abs_dT_at_m'][1]:.3f}) | {d['mean_abs_dT_K']:.4f} | "
                    f"{fmt_jump(d['jump_gap_K'])} / {fmt_jump(d['jump_intact_K'])} |\n")
    fig, axes = plt.subplots(len(panels), 2, figsize=(11, 4.2 * len(panels)), squeeze=False)
    for row, (name, g, i, (x, y, tg, ti, diff), pts) in enumerate(panels):
        ax = axes[row][0]
        lim = max(float(np.nanmax(np.abs(diff))), 1e-6)
        im = ax.imshow(diff, origin="lower", cmap="RdBu_r", vmin=-lim, vmax=lim,
                       extent=(x[0], x[-1], y[0], y[-1]))
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "k.", ms=2)
        fig.colorbar(im, ax=ax, label="T_gap − T_intact (K)")
        ax.set(title=f"{name}: end of heating", xlabel="x (m)", ylabel="y (m)")
        ax.set_aspect("equal")
        ax = axes[row][1]
        mid = macro_middle(g["centre"], g["bore_radius"], g["macro"])
        if mid:
            radius, angle = mid
            for t, label, style in ((tg, "gap", "C0-"), (ti, "intact", "C3--")):
                a, v = circle_profile(x, y, t, g["centre"], radius)
                rel = ((a - angle + 180.0) % 360.0) - 180.0  # no wrap at ±180° near the crack
                order = np.argsort(rel)
                ax.plot(angle + rel[order], v[order], style, label=label)
            ax.axvline(angle, color="k", lw=0.8, alpha=0.5)
            ax.set(title=f"around r = {100 * radius:.1f} cm (line: the macro-crack)",
                   xlabel="angle (°)", ylabel="T (°C)", xlim=(angle - 40, angle + 40))
            ax.legend(fontsize=8)
        else:
            ax.set_axis_off()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crack_heat.png"), dpi=100)
    plt.close(fig)
    print(open(os.path.join(out, "comparison.md")).read())


if __name__ == "__main__":
    main()
