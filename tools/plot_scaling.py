#!/usr/bin/env python3
"""Table and plot of the DEM cost against size from Google Benchmark JSON files.

Usage: tools/plot_scaling.py OUT_DIR RESULT.json [RESULT.json ...]

Reads the DemStepScaling/expanded/grains:N entries of the given files (written by
`thermodem-bench --benchmark_format=json`; one file per process, since the memory counters
are the process's), writes OUT_DIR/dem_scaling.csv and OUT_DIR/dem_scaling.png (µs per
grain-step and resident bytes per grain against the number of grains).
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = ["grains", "contact_candidates", "contacts_touching", "bonds_intact",
          "us_per_grain_step", "rss_bytes_per_grain", "peak_rss_bytes_per_grain"]


def read_rows(paths):
    rows = []
    for path in paths:
        try:
            data = json.loads(Path(path).read_text())
        except (OSError, json.JSONDecodeError) as error:
            sys.exit(f"{path}: not a readable benchmark JSON file ({error})")
        for bench in data.get("benchmarks", []):
            if not bench.get("name", "").startswith("DemStepScaling/expanded/"):
                continue
            if bench.get("run_type", "iteration") != "iteration":
                continue
            rows.append({key: bench[key] for key in FIELDS})
    if not rows:
        sys.exit("no DemStepScaling/expanded entries in " + ", ".join(paths))
    return sorted(rows, key=lambda r: r["grains"])


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    rows = read_rows(sys.argv[2:])
    with open(out / "dem_scaling.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (int(v) if k not in ("us_per_grain_step",) else f"{v:.4f}")
                             for k, v in r.items()})
    grains = [r["grains"] for r in rows]
    fig, (cost, memory) = plt.subplots(1, 2, figsize=(10, 4))
    cost.semilogx(grains, [r["us_per_grain_step"] for r in rows], "o-")
    cost.set_ylim(0, 1.2 * max(r["us_per_grain_step"] for r in rows))
    cost.set_xlabel("grains")
    cost.set_ylabel("µs per grain-step (one thread)")
    cost.set_title("DEM step cost against size")
    cost.grid(True, which="both", alpha=0.3)
    memory.semilogx(grains, [r["rss_bytes_per_grain"] / 1e3 for r in rows], "s-",
                    label="resident after set-up")
    memory.semilogx(grains, [r["peak_rss_bytes_per_grain"] / 1e3 for r in rows], "^--",
                    label="peak (meshing included)")
    memory.set_yscale("log")
    memory.set_xlabel("grains")
    memory.set_ylabel("kB per grain (whole process)")
    memory.set_title("Memory per grain")
    memory.legend()
    memory.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "dem_scaling.png", dpi=120)
    print(f"wrote {out / 'dem_scaling.csv'} and {out / 'dem_scaling.png'}")


if __name__ == "__main__":
    main()
