#!/usr/bin/env python3
"""PNG figures of a thermodem run folder.

Usage: python3 -m thermodem.figures OUTDIR

Writes, next to the data:
  stress_strain.png   axial stress vs axial strain (when the run had two platens)
  test_result.png     ([test] runs, the paper's Figs. 11-12) damage pattern beside the
                      stress-strain curve (compression) or platen force vs closure (Brazilian)
  history.png         kinetic energy and unbalanced-force ratio vs time
  cracks.png          the last grain outlines with broken bonds coloured by mode
  temperature_profiles.png  (heat-only runs) T(x) along the middle row at each snapshot,
                      against Eq. 21 (fixed temperatures) or Eq. 25 (fixed flux)
  (coupled runs, with profiles.csv)
  temperature_profiles.png  grain temperatures binned along x at each output time, against
                      Eq. 21 (fixed temperatures, as Θ) or Eq. 25 (fixed flux)
  thermal_stress_profiles.png  σ_y along x (compression positive) against Eq. 22,
                      σ_y = E α (T(x, t) − T0), E from the run's modulus probe
  thermal_expansion.png  (uniform heating) strain and mean stress against temperature, with
                      α ΔT and E α ΔT
  coupled_state.png   (every coupled run) grain temperatures, cracks by mode over the
                      minerals, broken bonds against the (borehole or highest) temperature
  radial_profiles.png (a heated borehole) T, hoop and radial stress against the distance
                      from the borehole centre at each output time
  The slab profiles are drawn against Eqs. 21-25 only where the lattice sides are the
  paper's benchmarks.
Reads history.csv, cracks.csv, profiles.csv and the last grains_*.vtu (VTK XML written by
thermodem).
"""
import csv
import glob
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from thermodem.vtk_xml import read_vtk  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: [float(r[k]) if k != "mode" else r[k] for r in rows] for k in rows[0]}


def read_vtu_cells(vtu):
    """The cells of a thermodem .vtu as polygons, and its data arrays by name (numpy)."""
    _, arrays = read_vtk(vtu)
    pts = list(map(float, arrays["points"]))
    xy = [(pts[i], pts[i + 1]) for i in range(0, len(pts), 3)]
    conn = list(map(int, arrays["connectivity"]))
    offsets = list(map(int, arrays["offsets"]))
    polys, start = [], 0
    for end in offsets:
        polys.append([xy[k] for k in conn[start:end]])
        start = end
    return polys, arrays


def read_polygons(vtu):
    return read_vtu_cells(vtu)[0]


def draw_stress_strain(ax, hist, summary, title):
    """Axial stress vs axial (platen) strain, titled with E and the peak stress."""
    ax.plot([100 * e for e in hist["axial_strain"]], [s / 1e6 for s in hist["axial_stress_Pa"]], "k-")
    if summary.get("youngs_modulus_Pa"):
        title += f": E = {summary['youngs_modulus_Pa'] / 1e9:.1f} GPa"
    if summary.get("peak_stress_Pa"):
        title += f", $\\sigma_c$ = {summary['peak_stress_Pa'] / 1e6:.1f} MPa"
    ax.set(xlabel="axial strain (%)", ylabel="axial stress (MPa)", title=title)
    ax.grid(alpha=0.3)


def plot_stress_strain(out, hist, summary):
    if "axial_strain" not in hist:
        return
    fig, ax = plt.subplots(figsize=(5, 4))
    draw_stress_strain(ax, hist, summary, "uniaxial compression")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stress_strain.png"), dpi=150)
    plt.close(fig)


MINERAL_GREYS = ["0.92", "0.75", "0.6", "0.45", "0.3"]


def convex_hull(points):
    """The convex hull of 2D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def half(seq):
        chain = []
        for p in seq:
            while len(chain) >= 2 and ((chain[-1][0] - chain[-2][0]) * (p[1] - chain[-2][1]) -
                                       (chain[-1][1] - chain[-2][1]) * (p[0] - chain[-2][0])) <= 0:
                chain.pop()
            chain.append(p)
        return chain[:-1]

    return half(pts) + half(reversed(pts))


def projection_plane(summary):
    """The plane a 3D run's damage pattern is drawn in (axis indices), None for 2D runs: x-y
    across a Brazilian disc (axis z), x-z along a compression's axis z."""
    if summary.get("dimension") != 3:
        return None
    return (0, 1) if summary.get("test") == "brazilian" else (0, 2)


def read_vtu_projections(vtu, plane):
    """The polyhedra of a 3D thermodem .vtu projected onto `plane`: each cell's silhouette
    (the hull of its projected vertices), and the data arrays by name."""
    _, arrays = read_vtk(vtu)
    pts = list(map(float, arrays["points"]))
    conn = list(map(int, arrays["connectivity"]))
    polys, start = [], 0
    for end in map(int, arrays["offsets"]):
        polys.append(convex_hull([(pts[3 * k + plane[0]], pts[3 * k + plane[1]])
                                  for k in conn[start:end]]))
        start = end
    return polys, arrays


def draw_pattern(ax, out, cracks, by_mineral=False, plane=None):
    """Grains of the last snapshot (shaded by material when `by_mineral`) with the broken
    bonds coloured by mode; False if no VTK. A 3D run (`plane`: two axis indices) draws its
    grains' silhouettes and the cracks' centroids projected onto that plane."""
    vtus = sorted(glob.glob(os.path.join(out, "grains_*.vtu")))
    if not vtus:
        return False
    if plane is None:
        polys, arrays = read_vtu_cells(vtus[-1])
    else:
        polys, arrays = read_vtu_projections(vtus[-1], plane)
    axis = "xyz"
    h, v = ("x", "y") if plane is None else (axis[plane[0]], axis[plane[1]])
    face = "0.85"
    if by_mineral:
        face = [MINERAL_GREYS[m % len(MINERAL_GREYS)] for m in arrays["material"]]
        for m, name in enumerate(arrays.get("material_names", [])):
            ax.plot([], [], "s", color=MINERAL_GREYS[m % len(MINERAL_GREYS)], label=name)
    ax.add_collection(PolyCollection(polys, facecolor=face, edgecolor="0.5", linewidth=0.2))
    edge = "0.5" if plane is None else "none"
    ax.collections[-1].set_edgecolor(edge)
    if plane is not None:
        ax.collections[-1].set_alpha(0.35)
    if cracks:
        for mode, colour in (("tensile", "tab:red"), ("shear", "tab:blue")):
            xs = [x for x, m in zip(cracks[f"{h}_m"], cracks["mode"]) if m == mode]
            ys = [y for y, m in zip(cracks[f"{v}_m"], cracks["mode"]) if m == mode]
            ax.plot(xs, ys, ".", color=colour, markersize=3, label=f"{mode} ({len(xs)})")
        ax.legend(loc="upper right", fontsize=8)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set(xlabel=f"{h} (m)", ylabel=f"{v} (m)")
    if plane is not None:
        ax.text(0.02, 0.02, f"3D, projected on {h}-{v}", transform=ax.transAxes, fontsize=8)
    return True


def plot_lab_test(out, hist, cracks, summary):
    """The paper's Figs. 11 and 12: (a) damage pattern, (b) stress-strain (compression) or
    platen force-displacement (Brazilian) curve. Writes test_result.png (and
    force_displacement.png for a Brazilian test)."""
    brazilian = summary.get("test") == "brazilian"
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 5), gridspec_kw={"width_ratios": [1, 1.2]})
    if not draw_pattern(a, out, cracks, plane=projection_plane(summary)):
        a.text(0.5, 0.5, "no grains_*.vtu\n(set vtk_interval_steps)", ha="center",
               transform=a.transAxes)
    a.set_title("(a) damage pattern")
    if brazilian:
        disp = [1e3 * (hist["platen_bottom_displacement_m"][i] + hist["platen_top_displacement_m"][i])
                for i in range(len(hist["step"]))]
        force = [0.5e-3 * (hist["platen_bottom_force_N"][i] + hist["platen_top_force_N"][i])
                 for i in range(len(hist["step"]))]
        b.plot(disp, force, "k-")
        fmax = summary["peak_force_N"] / 1e3
        b.axhline(fmax, color="tab:red", lw=0.8, ls="--")
        b.set(xlabel="platen closure (mm)", ylabel="platen force (kN)",
              title=f"(b) $F_{{max}}$ = {fmax:.1f} kN, $\\sigma_t$ = 2F/($\\pi$Dt) = "
                    f"{summary['tensile_strength_Pa'] / 1e6:.2f} MPa")
        b.grid(alpha=0.3)
    else:
        draw_stress_strain(b, hist, summary, "(b)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "test_result.png"), dpi=150)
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


def plot_cracks(out, cracks, summary=None):
    fig, ax = plt.subplots(figsize=(5, 7))
    if draw_pattern(ax, out, cracks, plane=projection_plane(summary or {})):
        ax.set_title("grains and broken bonds")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "cracks.png"), dpi=150)
    plt.close(fig)


def read_vti_grid(path):
    """The node positions along x and y and the temperatures (NaN in void cells) of the
    middle z-layer of a thermodem .vti file: x, y (lists, m) and T[j][i] (numpy, °C)."""
    root, arrays = read_vtk(path)
    image = root.find("ImageData")
    ext = list(map(int, image.get("WholeExtent").split()))
    origin = list(map(float, image.get("Origin").split()))
    spacing = float(image.get("Spacing").split()[0])
    nx, ny, nz = ext[1] + 1, ext[3] + 1, ext[5] + 1
    k = nz // 2
    temps = np.asarray(arrays["temperature_C"])[k * nx * ny:(k + 1) * nx * ny].reshape(ny, nx)
    return ([origin[0] + i * spacing for i in range(nx)],
            [origin[1] + j * spacing for j in range(ny)], temps)


def read_vti_row(path):
    """x positions and temperatures along the middle row (y) of a thermodem .vti file."""
    x, y, temps = read_vti_grid(path)
    return x, [float(v) for v in temps[len(y) // 2]]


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
             and not right.get("ramp_C_per_s")
             and left.get("temperature_C") != right.get("temperature_C"))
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


def analytic_temperature(th, x, t):
    """T(x, t) of Eq. 21 or Eq. 25 when the lattice sides are the paper's, else None."""
    left, right = th["sides"]["left"], th["sides"]["right"]
    L, kappa = th["length_m"], th["diffusivity_m2_s"]
    if (left["type"] == right["type"] == "fixed_temperature" and not left.get("ramp_C_per_s")
            and not right.get("ramp_C_per_s") and "table_s_C" not in left
            and left["temperature_C"] != right["temperature_C"]):
        t1, t2 = left["temperature_C"], right["temperature_C"]
        return t2 + (t1 - t2) * slab_theta(x / L, t * kappa / L ** 2)
    if left["type"] == "fixed_flux":
        k = kappa * th["heat_capacity_per_volume_J_m3K"]
        return th["initial_temperature_C"] + semi_infinite(x, t, left["flux_W_m2"], k, kappa)
    return None


def single_alpha(summary):
    alphas = {m["thermal_expansion_per_K"] for m in summary["materials"] if m["area_fraction"] > 0}
    return alphas.pop() if len(alphas) == 1 else None


def save_figure(fig, axes, path, legend_size=8, dpi=150):
    """Grid and legend on each of `axes`, tight layout, saved to `path`, closed."""
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def plot_coupled_profiles(out, summary):
    prof = read_csv(os.path.join(out, "profiles.csv"))
    if not prof:
        return
    th = summary["thermal"]
    t0 = summary["reference_temperature_C"]
    E, alpha = summary.get("youngs_modulus_Pa"), single_alpha(summary)
    times = sorted(set(prof["time_s"]))
    left, right = th["sides"]["left"], th["sides"]["right"]
    # the slab benchmark of Eq. 21: two sides at different fixed temperatures
    fixed = (left["type"] == right["type"] == "fixed_temperature"
             and left.get("temperature_C") != right.get("temperature_C"))
    slab = analytic_temperature(th, 0.5 * th["length_m"], max(times)) is not None
    fixed = fixed and slab  # Θ only where Eq. 21 applies
    figT, axT = plt.subplots(figsize=(6, 4.2))
    figS, axS = plt.subplots(figsize=(6, 4.2))
    L = th["length_m"]
    fine = [L * j / 400 for j in range(401)]
    for i, t in enumerate(times):
        if t <= 0:
            continue
        rows = [j for j, tt in enumerate(prof["time_s"]) if tt == t]
        xs = [prof["x_m"][j] for j in rows]
        temps = [prof["temperature_C"][j] for j in rows]
        sy = [-prof["stress_yy_Pa"][j] / 1e6 for j in rows]
        fo, colour = prof["fourier_number"][rows[0]], f"C{i % 10}"
        exact = [analytic_temperature(th, x, t) for x in fine]
        if fixed:
            t1, t2 = left["temperature_C"], right["temperature_C"]
            axT.plot([x / L for x in xs], [(v - t2) / (t1 - t2) for v in temps], "o", color=colour,
                     ms=3, label=f"Fo = {fo:.3g}")
            if exact[0] is not None:
                axT.plot([x / L for x in fine], [(v - t2) / (t1 - t2) for v in exact], "-",
                         color=colour, lw=1)
        else:
            axT.plot(xs, temps, "o", color=colour, ms=3, label=f"Fo = {fo:.3g}")
            if exact[0] is not None:
                axT.plot(fine, exact, "-", color=colour, lw=1)
        axS.plot(xs, sy, "o", color=colour, ms=3, label=f"Fo = {fo:.3g}")
        if exact[0] is not None and E and alpha is not None:
            axS.plot(fine, [E * alpha * (v - t0) / 1e6 for v in exact], "-", color=colour, lw=1)
    if fixed:
        axT.set(xlabel="X = x / L", ylabel="Θ = (T − T₂)/(T₁ − T₂)",
                title="grain temperatures (dots) vs Eq. 21 (lines)")
    elif slab:
        axT.set(xlabel="x (m)", ylabel="T (°C)", title="grain temperatures (dots) vs Eq. 25 (lines)")
    else:
        axT.set(xlabel="x (m)", ylabel="T (°C)", title="grain temperatures, binned along x")
    e_text = f", E = {E / 1e9:.4g} GPa" if E else ""
    if slab and E and alpha is not None:
        axS.set(xlabel="x (m)", ylabel="σ_y (MPa, compression +)",
                title=f"thermal stress (dots) vs Eq. 22 E α ΔT (lines){e_text}")
    else:
        axS.set(xlabel="x (m)", ylabel="σ_y (MPa, compression +)",
                title="σ_y of the grains, binned along x")
    save_figure(figT, [axT], os.path.join(out, "temperature_profiles.png"))
    save_figure(figS, [axS], os.path.join(out, "thermal_stress_profiles.png"))


def plot_uniform_heating(out, hist, summary):
    t0 = summary["reference_temperature_C"]
    dT = [t - t0 for t in hist["temperature_mean_C"]]
    E, alpha = summary.get("youngs_modulus_Pa"), single_alpha(summary)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.plot(dT, hist["strain_xx"], "o", ms=4, label="ε_x")
    a1.plot(dT, hist["strain_yy"], "s", ms=3, label="ε_y")
    if alpha is not None:
        a1.plot(dT, [alpha * d for d in dT], "k-", lw=1, label="α ΔT (Eq. 17)")
    a1.set(xlabel="ΔT (°C)", ylabel="strain", title="specimen strain (best-fit affine)")
    # With a modulus probe the run is a constrained expansion (MPa against α ΔT E); without
    # one the specimen is free and the stress is the residual of the relaxation (Pa).
    unit, scale = ("MPa", 1e6) if E else ("Pa", 1.0)
    a2.plot(dT, [-s / scale for s in hist["stress_yy_Pa"]], "o", ms=4, label="−σ_y")
    a2.plot(dT, [-s / scale for s in hist["stress_xx_Pa"]], "s", ms=3, label="−σ_x")
    if E and alpha is not None:
        a2.plot(dT, [E * alpha * d / 1e6 for d in dT], "k-", lw=1,
                label=f"α ΔT E (Eq. 18), E = {E / 1e9:.4g} GPa")
    if not E and "grain_stress_max_Pa" in hist:
        a2.plot(dT, hist["grain_stress_max_Pa"], "^", ms=3, label="largest grain |σ|")
    held = any(k.startswith("boundary_") for k in hist)
    title = ("mean stress" if E else
             "mean stress (held boundaries)" if held else
             "stresses (free: zero up to the relaxation residual)")
    a2.set(xlabel="ΔT (°C)", ylabel=f"stress ({unit}, compression +)", title=title)
    save_figure(fig, [a1, a2], os.path.join(out, "thermal_expansion.png"))


def grain_series(out):
    """[(time, path)] of every grains_*.vtu listed in series.pvd (empty without one)."""
    pvd = os.path.join(out, "series.pvd")
    if not os.path.exists(pvd):
        return []
    return [(float(d.get("timestep")), os.path.join(out, d.get("file")))
            for d in ET.parse(pvd).getroot().iter("DataSet") if d.get("part") == "0"]


def plot_coupled_state(out, hist, cracks, summary):
    """coupled_state.png: for any coupled run, the temperature field on the grains, the
    cracks by mode over the mineral map, and the broken bonds against temperature."""
    series = grain_series(out)
    if not series:
        return
    time, path = series[-1]
    polys, arrays = read_vtu_cells(path)
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.6))
    if "temperature_C" in arrays:
        pc = PolyCollection(polys, array=np.asarray(arrays["temperature_C"]), cmap="inferno",
                            edgecolor="none")
        a.add_collection(pc)
        fig.colorbar(pc, ax=a, label="T (°C)")
    a.set_title(f"grain temperatures at t = {time:.4g} s")
    draw_pattern(b, out, cracks, by_mineral=True)
    b.set_title("cracks over the minerals")
    b.legend(fontsize=7, loc="upper right")
    a.set_aspect("equal")
    a.autoscale_view()
    a.set(xlabel="x (m)", ylabel="y (m)")
    bonds = summary["bonds"]
    broken = [bonds - n for n in hist["bonds_intact"]]
    key = "borehole_temperature_C" if "borehole_temperature_C" in hist else "temperature_max_C"
    c.plot(hist[key], broken, "k.-", ms=3)
    c.set(xlabel="borehole wall temperature (°C)" if key.startswith("borehole")
          else "highest grain temperature (°C)", ylabel="broken bonds",
          title=f"broken bonds ({summary['bonds_broken']} of {bonds})")
    c.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "coupled_state.png"), dpi=130)
    plt.close(fig)


def plot_radial_profiles(out, summary):
    """radial_profiles.png (a heated borehole): grain temperature and radial / hoop stress
    against the distance from the borehole centre, binned, at each output time."""
    bh = summary["borehole"]
    cx, cy = bh["centre_m"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for i, (time, path) in enumerate(grain_series(out)):
        polys, arrays = read_vtu_cells(path)
        if "temperature_C" not in arrays:
            continue
        centre = np.array([np.mean(p, axis=0) for p in polys])
        d = centre - [cx, cy]
        r = np.hypot(d[:, 0], d[:, 1])
        u = d / np.maximum(r, 1e-300)[:, None]
        s = np.asarray(arrays["stress"]).reshape(-1, 9)
        sxx, sxy, syy = s[:, 0], s[:, 1], s[:, 4]
        srr = u[:, 0] ** 2 * sxx + 2 * u[:, 0] * u[:, 1] * sxy + u[:, 1] ** 2 * syy
        stt = u[:, 1] ** 2 * sxx - 2 * u[:, 0] * u[:, 1] * sxy + u[:, 0] ** 2 * syy
        edges = np.linspace(bh["radius_m"], min(bh["half_width_m"]), 13)
        which = np.digitize(r, edges) - 1
        mid, temps, radial, hoop = [], [], [], []
        for k in range(len(edges) - 1):
            sel = which == k
            if sel.any():
                mid.append(0.5 * (edges[k] + edges[k + 1]))
                temps.append(np.mean(np.asarray(arrays["temperature_C"])[sel]))
                radial.append(np.mean(srr[sel]) / 1e6)
                hoop.append(np.mean(stt[sel]) / 1e6)
        colour = f"C{i % 10}"
        a.plot(mid, temps, "o-", color=colour, ms=3, label=f"t = {time:.4g} s")
        b.plot(mid, hoop, "o-", color=colour, ms=3, label=f"σ_θθ, t = {time:.4g} s")
        b.plot(mid, radial, "s--", color=colour, ms=2)
    a.set(xlabel="distance from the borehole centre (m)", ylabel="T (°C)",
          title="grain temperature, binned by radius")
    b.set(xlabel="distance from the borehole centre (m)", ylabel="stress (MPa, tension +)",
          title="hoop σ_θθ (lines) and radial σ_rr (dashed)")
    save_figure(fig, [a, b], os.path.join(out, "radial_profiles.png"), legend_size=7, dpi=130)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: python3 -m thermodem.figures OUTDIR")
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
    if summary.get("kind") == "coupled":
        if "thermal" in summary:
            plot_coupled_profiles(out, summary)
        else:
            plot_uniform_heating(out, hist, summary)
        if "borehole" in summary:
            plot_radial_profiles(out, summary)
        plot_coupled_state(out, hist, cracks, summary)
        plot_cracks(out, cracks)
        print(f"figures written to {out}")
        return
    if summary.get("test"):
        plot_lab_test(out, hist, cracks, summary)
    if summary.get("test") != "brazilian":
        plot_stress_strain(out, hist, summary)
    plot_history(out, hist)
    plot_cracks(out, cracks, summary)
    print(f"figures written to {out}")


if __name__ == "__main__":
    main()
