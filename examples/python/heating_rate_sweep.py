#!/usr/bin/env python3
"""A parameter sweep: the critical borehole temperature against the heating rate.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/heating_rate_sweep.py \
        [OUT] [--rates 0.5,1,2]

The small heated-borehole specimen of tests/app/small_borehole.toml (244 grains, 8 cm square,
1 cm borehole). Each rate heats the wall to the same 320 °C (end time 300 °C / rate); the
critical temperature is where the crack rate takes off (summary.json,
critical_borehole_temperature_C). Writes OUT/critical_vs_rate.csv and .png.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import thermodem  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
parser = argparse.ArgumentParser()
parser.add_argument("out", nargs="?", default="runs/python_heating_rate_sweep")
parser.add_argument("--rates", default="0.5,1,2", help="wall heating rates (°C/s)")
args = parser.parse_args()
rates = [float(r) for r in args.rates.split(",")]

base = thermodem.Scenario.from_file(os.path.join(ROOT, "tests/app/small_borehole.toml"))
rows = []
for rate in rates:
    sc = base.copy()
    sc["thermal"]["region"][0]["condition"]["ramp_C_per_s"] = rate
    sc["thermal.end_time_s"] = 300.0 / rate
    sc["thermal.output_times_s"] = [0.0, 300.0 / rate]
    folder = os.path.join(args.out, f"rate_{rate:g}")
    thermodem.Simulation(sc, folder, overwrite=True).run()
    s = thermodem.read_run(folder).summary
    rows.append((rate, s["critical_borehole_temperature_C"], s["bonds_broken"]))
    print(f"rate {rate:g} °C/s: critical {rows[-1][1]} °C, {rows[-1][2]} bonds broken")

with open(os.path.join(args.out, "critical_vs_rate.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["rate_C_per_s", "critical_borehole_temperature_C", "bonds_broken"])
    w.writerows(rows)
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot([r[0] for r in rows], [r[1] if r[1] is not None else float("nan") for r in rows], "o-")
ax.set_xscale("log")
ax.set_xlabel("borehole heating rate (°C/s)")
ax.set_ylabel("critical borehole temperature (°C)")
fig.tight_layout()
fig.savefig(os.path.join(args.out, "critical_vs_rate.png"), dpi=120)
