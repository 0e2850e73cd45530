#!/usr/bin/env bash
# A small heterogeneous coupled run (tests/app/small_coupled.toml) writes every coupled output:
# history.csv with the coupled columns, profiles.csv, cracks.csv with the crack temperature,
# grains VTK with temperature_C, lattice .vti snapshots listed in series.pvd, summary.json
# with the realised material fractions, and the figures; and it is bitwise identical at 1
# and 2 threads.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$exe" run "$scenario" -o "$work/t1" --threads 1 --quiet
"$exe" run "$scenario" -o "$work/t2" --threads 2 --quiet --no-figures
for f in history.csv profiles.csv cracks.csv; do cmp "$work/t1/$f" "$work/t2/$f"; done
/usr/bin/python3 - "$work/t1" "$(dirname "$exe")/python" <<'PY'
import csv, json, math, os, sys, xml.etree.ElementTree as ET
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from thermodem.vtk_xml import read_vtk
s = json.load(open(os.path.join(out, "summary.json")))
assert s["kind"] == "coupled" and s["mode"] == "quasi_static", s
fractions = {m["name"]: m["area_fraction"] for m in s["materials"]}
assert abs(fractions["soft"] - 0.3) <= 1 / 72 + 1e-12, fractions  # within one grain of 72
assert abs(fractions["stiff"] - 0.7) <= 1 / 72 + 1e-12, fractions
hist = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
assert len(hist) == 1 + s["increments"], len(hist)
for col in ("equilibrium_ratio", "temperature_mean_C", "strain_xx", "probe_middle_C"):
    assert col in hist[0], col
assert float(hist[-1]["temperature_max_C"]) <= 320 + 1e-9, hist[-1]
cracks = list(csv.DictReader(open(os.path.join(out, "cracks.csv"))))
assert len(cracks) >= 5, len(cracks)
# the mean of two grains' temperatures, within rounding of the bounds
assert all(20 - 1e-9 <= float(c["temperature_C"]) <= 320 + 1e-9 for c in cracks), cracks[:3]
prof = list(csv.DictReader(open(os.path.join(out, "profiles.csv"))))
times = sorted({float(r["time_s"]) for r in prof})  # output times on whole lattice steps
dt = s["thermal"]["time_step_s"]
assert len(times) == 3 and all(abs(a - b) <= 0.5 * dt for a, b in zip(times, (0, 20, 60))), times
parts = {}
for d in ET.parse(os.path.join(out, "series.pvd")).getroot().iter("DataSet"):
    parts.setdefault(d.get("part"), []).append(d.get("file"))
assert len(parts["0"]) == len(parts["1"]) == len(parts["2"]) == 3, parts
temps = read_vtk(os.path.join(out, parts["0"][-1]))[1]["temperature_C"]
# full precision in the binary VTK: the interpolated field is within round-off of its bounds
assert len(temps) == 72 and all(20 - 1e-9 <= float(t) <= 320 + 1e-9 for t in temps), temps[:4]
for png in ("temperature_profiles.png", "thermal_stress_profiles.png", "cracks.png",
            "coupled_state.png"):
    assert os.path.getsize(os.path.join(out, png)) > 1000, png
print(f"coupled outputs: ok; {len(cracks)} cracks, identical at 1 and 2 threads")
PY
