#!/usr/bin/env python3
"""A callback that changes a boundary condition between thermal increments.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/boundary_callback.py [OUT]

The heterogeneous plate of tests/app/small_coupled.toml (12 × 6 grains, heated from its left
side) is held at both ends while it heats; after half the heating the callback releases the
right end (its grains become free), so the thermal stress there relaxes. The callback records
the reaction of the right end after every increment; OUT/reaction.png plots it.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import thermodem  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = sys.argv[1] if len(sys.argv) > 1 else "runs/python_boundary_callback"

sc = thermodem.Scenario.from_file(os.path.join(ROOT, "tests/app/small_coupled.toml"))
sc["group"] = [{"name": side, "select": "band", "side": side, "width_m": 0.005}
               for side in ("left", "right")]
sc["boundary"] = [{"group": side, "velocity_x_m_s": 0.0} for side in ("left", "right")]
sim = thermodem.Simulation(sc, out, overwrite=True)
right = sim.group("right")
end_time = sc["thermal.end_time_s"]
times, reaction = [], []


def release_half_way(s):
    t = s.thermal_time
    times.append(t)
    reaction.append(s.forces[right, 0].sum())  # force the grains receive (N), x
    if t >= 0.5 * end_time and not getattr(release_half_way, "done", False):
        s.prescribe_velocity(right)  # no component given: the grains are free
        release_half_way.done = t
        print(f"t = {t:.1f} s: right end released")


sim.run(callback=release_half_way)
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot(times, np.array(reaction), "o-")
ax.axvline(release_half_way.done, color="grey", lw=0.8, label="right end released")
ax.legend()
ax.set_xlabel("time (s)")
ax.set_ylabel("x force on the right end (N)")
fig.tight_layout()
fig.savefig(os.path.join(out, "reaction.png"), dpi=120)
print(f"{sim.stop_reason}: {sim.bond_count - sim.bonds_intact} bonds broken; {out}/reaction.png")
