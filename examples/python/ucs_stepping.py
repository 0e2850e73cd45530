#!/usr/bin/env python3
"""Step a uniaxial compression test from Python and watch it, then plot its curve.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/ucs_stepping.py [OUT]

The calibrated granite cylinder section of examples/calibration/ucs_triangles_1cm.toml
(sphero-triangles, 1 cm). Every 10 000 DEM steps it prints the platen stress (numpy view of the
engine's arrays: no copy) and the bonds broken; at the end it reads the run folder back and
plots stress against strain (OUT/stress_strain.png).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import thermodem  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = sys.argv[1] if len(sys.argv) > 1 else "runs/python_ucs"

sc = thermodem.Scenario.from_file(os.path.join(ROOT, "examples/calibration/ucs_triangles_1cm.toml"))
sc["output.figures"] = False
sim = thermodem.Simulation(sc, out, overwrite=True)
while not sim.finished:
    sim.step(10000)
    broken = sim.bond_count - sim.bonds_intact
    y = sim.positions[:, 1]  # (grains, 2) view: this is the engine's memory
    print(f"step {sim.step_count:6d}: height {y.max() - y.min():.5f} m, {broken} bonds broken")
sim.finish()

run = sim.results()
h = run.history
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot(h["specimen_axial_strain"] * 1e3, h["axial_stress_Pa"] / 1e6)
ax.set_xlabel("axial strain (‰)")
ax.set_ylabel("axial stress (MPa)")
ax.set_title(f"σc = {run.summary['peak_stress_Pa'] / 1e6:.1f} MPa, "
             f"E = {run.summary['youngs_modulus_Pa'] / 1e9:.1f} GPa")
fig.tight_layout()
fig.savefig(os.path.join(out, "stress_strain.png"), dpi=120)
print(f"stop: {sim.stop_reason}; figure {os.path.join(out, 'stress_strain.png')}")
