#!/usr/bin/env python3
"""PNG figures of a thermodem run folder.

Usage: plot_run.py OUTDIR

Writes, next to the data:
  stress_strain.png   axial stress vs axial strain (when the run had two platens)
  history.png         kinetic energy and unbalanced-force ratio vs time
  cracks.png          the last grain outlines with broken bonds coloured by mode
  temperature_profiles.png  (heat-only runs) T(x) along the middle row at each snapshot,
                      against Eq. 21 (fixed temperatures) or Eq. 25 (fixed flux)
Reads history.csv, cracks.csv and the last grains_*.vtu (VTK XML written by thermodem).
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


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: [float(r[k]) if k != "mode" else r[k] for r in rows] for k in rows[0]}


def read_polygons(vtu):
    root = ET.parse(vtu).getroot()
    arrays = {a.get("Name"): a.text.split() for a in root.iter("DataArray")}
    pts = list(map(float, arrays["points"]))
    xy = [(pts[i], pts[i + 1]) for i in range(0, len(pts), 3)]
    conn = list(map(int, arrays["connectivity"]))
    offsets = list(map(int, arrays["offsets"]))
    polys, start = [], 0
    for end in offsets:
        polys.append([xy[k] for k in conn[start:end]])
        start = end
    return polys


def plot_stress_strain(out, hist, summary):
    if "axial_strain" not in hist:
        return
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot([100 * e for e in hist["axial_strain"]], [s / 1e6 for s in hist["axial_stress_Pa"]], "k-")
    title = "uniaxial compression"
    if summary.get("youngs_modulus_Pa"):
        title += f": E = {summary['youngs_modulus_Pa'] / 1e9:.1f} GPa"
    if summary.get("peak_stress_Pa"):
        title += f", $\\sigma_c$ = {summary['peak_stress_Pa'] / 1e6:.1f} MPa"
    ax.set(xlabel="axial strain (%)", ylabel="axial stress (MPa)", title=title)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stress_strain.png"), dpi=150)
    plt.close(fig)


def plot_history(out, hist):
    fig, (a, b) = plt.subplots(2, 1, figsize=(5, 5), sharex=True)
    a.semilogy(hist["time_s"], [max(k, 1e-30) for k in hist["kinetic_energy_J"]], "k-")
    a.set(ylabel="kinetic energy (J)")
    b.semilogy(hist["time_s"], [max(r, 1e-30) for r in hist["unbalanced_force_ratio"]], "k-")
    b.set(xlabel="time (s)", ylabel="unbalanced-force ratio")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "history.png"), dpi=150)
    plt.close(fig)


def plot_cracks(out, cracks):
    vtus = sorted(glob.glob(os.path.join(out, "grains_*.vtu")))
    if not vtus:
        return
    polys = read_polygons(vtus[-1])
    fig, ax = plt.subplots(figsize=(5, 7))
    ax.add_collection(PolyCollection(polys, facecolor="0.85", edgecolor="0.5", linewidth=0.2))
    if cracks:
        for mode, colour in (("tensile", "tab:red"), ("shear", "tab:blue")):
            xs = [x for x, m in zip(cracks["x_m"], cracks["mode"]) if m == mode]
            ys = [y for y, m in zip(cracks["y_m"], cracks["mode"]) if m == mode]
            ax.plot(xs, ys, ".", color=colour, markersize=3, label=f"{mode} ({len(xs)})")
        ax.legend(loc="upper right", fontsize=8)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="grains and broken bonds")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cracks.png"), dpi=150)
    plt.close(fig)


def read_vti_row(path):
    """x positions and temperatures along the middle row (y) of a thermodem .vti file."""
    root = ET.parse(path).getroot()
    image = root.find("ImageData")
    ext = list(map(int, image.get("WholeExtent").split()))
    origin = list(map(float, image.get("Origin").split()))
    spacing = float(image.get("Spacing").split()[0])
    nx, ny = ext[1] + 1, ext[3] + 1
    nz = ext[5] + 1
    temps = [float(v) for v in root.find(".//DataArray[@Name='temperature_C']").text.split()]
    j, k = ny // 2, nz // 2
    row = temps[(k * ny + j) * nx:(k * ny + j) * nx + nx]
    return [origin[0] + i * spacing for i in range(nx)], row


def slab_theta(X, fo):
    """Eq. 21, summed to convergence."""
    total, n = 0.0, 1
    while True:
        decay = math.exp(-((n * math.pi) ** 2) * fo)
        if decay / n < 1e-17 or n > 100000:
            break
        total += math.sin(n * math.pi * X) / n * decay
        n += 1
    return 1 - X - 2 / math.pi * total


def semi_infinite(x, t, q, k, kappa):
    """Eq. 25."""
    return 2 * q / k * (math.sqrt(kappa * t / math.pi) * math.exp(-x * x / (4 * kappa * t))
                        - x / 2 * math.erfc(x / (2 * math.sqrt(kappa * t))))


def plot_thermal(out, summary):
    th = summary["thermal"]
    L = th["size_m"][0]
    kappa, k = th["diffusivity_m2_s"], th["conductivity_W_mK"]
    left, right = th["sides"]["left"], th["sides"]["right"]
    root = ET.parse(os.path.join(out, "series.pvd")).getroot()
    snaps = [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
    fixed = (left["type"] == right["type"] == "fixed_temperature" and not left.get("ramp_C_per_s")
             and not right.get("ramp_C_per_s"))
    flux = left["type"] == "fixed_flux"
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for i, (t, name) in enumerate(snaps):
        if t <= 0:
            continue
        fo = t * kappa / L ** 2
        xs, ts = read_vti_row(os.path.join(out, name))
        colour = f"C{i % 10}"
        fine = [L * j / 400 for j in range(401)]
        if fixed:
            t1, t2 = left["temperature_C"], right["temperature_C"]
            ax.plot([x / L for x in fine], [slab_theta(x / L, fo) for x in fine], "-", color=colour, lw=1)
            ax.plot([x / L for x in xs][::3], [(v - t2) / (t1 - t2) for v in ts][::3], "o", color=colour,
                    ms=3, label=f"Fo = {fo:.3g}")
        elif flux:
            ax.plot(fine, [semi_infinite(x, t, left["flux_W_m2"], k, kappa) + th["initial_temperature_C"]
                           for x in fine], "-", color=colour, lw=1)
            ax.plot(xs[::3], ts[::3], "o", color=colour, ms=3, label=f"Fo = {fo:.3g}")
        else:
            ax.plot(xs, ts, "-", color=colour, label=f"t = {t:.3g} s")
    if fixed:
        ax.set(xlabel="X = x / L", ylabel="Θ = (T − T₂)/(T₁ − T₂)", title="fixed temperature: LBM (dots) vs Eq. 21 (lines)")
    elif flux:
        ax.set(xlabel="x (m)", ylabel="T (°C)", title="fixed flux: LBM (dots) vs Eq. 25 (lines)")
    else:
        ax.set(xlabel="x (m)", ylabel="T (°C)", title="temperature along the middle row")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "temperature_profiles.png"), dpi=150)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_run.py OUTDIR")
    out = sys.argv[1]
    hist_path = os.path.join(out, "history.csv")
    if not os.path.exists(hist_path):
        sys.exit(f"{out}: no history.csv (is this a finished thermodem run folder?)")
    hist = read_csv(hist_path)
    summary_path = os.path.join(out, "summary.json")
    summary = json.load(open(summary_path)) if os.path.exists(summary_path) else {}
    if summary.get("kind") == "thermal":
        plot_thermal(out, summary)
        print(f"figures written to {out}")
        return
    cracks_path = os.path.join(out, "cracks.csv")
    cracks = read_csv(cracks_path) if os.path.exists(cracks_path) else {}
    plot_stress_strain(out, hist, summary)
    plot_history(out, hist)
    plot_cracks(out, cracks)
    print(f"figures written to {out}")


if __name__ == "__main__":
    main()
