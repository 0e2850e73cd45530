#!/usr/bin/env python3
"""Figure of a `thermodem calibrate` folder.

Usage: plot_calibration.py OUTDIR

Writes OUTDIR/fit_history.png: the objective J per evaluation (log scale, best so far as a
line), each targeted property as measured / target with the ±tolerance band, and each
parameter relative to its first value.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PROPERTIES = [
    ("youngs_modulus_Pa", "E"),
    ("compressive_strength_Pa", "$\\sigma_c$"),
    ("tensile_strength_Pa", "$\\sigma_t$"),
    ("poisson_ratio", "$\\nu$"),
]


def main(out):
    with open(os.path.join(out, "fit_history.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "calibration.json")) as f:
        summary = json.load(f)
    if not rows:
        return 0
    params = [k for k in rows[0] if k not in {"evaluation", "objective", "wall_s", "status"}
              and k not in dict(PROPERTIES)]
    ev = [int(r["evaluation"]) for r in rows]
    j = [float(r["objective"]) for r in rows]
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(6, 8), sharex=True)
    a.semilogy(ev, j, "k.", label="evaluation")
    best = [min(j[: i + 1]) for i in range(len(j))]
    a.semilogy(ev, best, "r-", label="best so far")
    a.set(ylabel="objective J")
    a.legend(fontsize=8)
    target = summary["target"]
    for key, name in PROPERTIES:
        if target.get(key) is None:
            continue
        ratio = [float(r[key]) / target[key] if r[key] not in ("nan", "") else math.nan
                 for r in rows]
        b.plot(ev, ratio, ".-", label=name)
    b.axhline(1.0, color="k", lw=0.8)
    b.set(ylabel="measured / target")
    b.legend(fontsize=8)
    for p in params:
        v = [float(r[p]) for r in rows]
        c.semilogy(ev, [x / v[0] for x in v], ".-", label=p)
    c.set(xlabel="evaluation", ylabel="parameter / first value")
    c.legend(fontsize=7)
    fig.suptitle(f"calibration: best J = {summary['objective']:.3g} at evaluation "
                 f"{summary['best_evaluation']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fit_history.png"), dpi=130)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
