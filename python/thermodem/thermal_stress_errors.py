#!/usr/bin/env python3
"""Error of a coupled slab run's thermal stress against the paper's Eq. 22 with Eq. 21 or 25.

    python3 -m thermodem.thermal_stress_errors RUN [RUN ...]

For each run folder of a §3.3 slab (examples/thermal_stress_*.toml) and each output time of
profiles.csv: the largest |σ_y − E α (T_exact(x, t) − T0)| over the interior bins (the first
and last column left out, as in tests/coupling/test_coupled_benchmarks.cpp), divided by the
peak analytic stress; E from the run's modulus probe, T_exact from Eq. 21 (fixed
temperatures) or Eq. 25 (fixed flux) as thermodem.figures draws them.
"""
import csv
import json
import os
import sys

from thermodem import figures as plot_run  # noqa: E402  (analytic_temperature: Eqs. 21 and 25)


def errors(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    E = summary["youngs_modulus_Pa"]
    alpha = summary["materials"][0]["thermal_expansion_per_K"]
    thermal = summary["thermal"]
    t0 = thermal["initial_temperature_C"]
    rows = list(csv.DictReader(open(os.path.join(run, "profiles.csv"))))
    out = []
    for t in sorted({float(r["time_s"]) for r in rows}):
        if t <= 0:
            continue
        at = [r for r in rows if float(r["time_s"]) == t]
        exact = [plot_run.analytic_temperature(thermal, float(r["x_m"]), t) for r in at]
        peak = max(abs(E * alpha * (T - t0)) for T in exact)
        worst = max(abs(-float(r["stress_yy_Pa"]) - E * alpha * (T - t0))
                    for r, T in zip(at[1:-1], exact[1:-1]))
        out.append((float(at[0]["fourier_number"]), worst / peak))
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for run in sys.argv[1:]:
        print(run + ": " + ", ".join(f"Fo {fo:.4g}: {e:.2e}" for fo, e in errors(run)))


if __name__ == "__main__":
    main()
