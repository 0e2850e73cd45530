#!/usr/bin/env bash
# A heat-only scenario runs on its own: temperature_NNNNNN.vti files with point data
# temperature_C, listed in series.pvd with their simulated time in seconds; probes and fluxes
# in history.csv; the steady flux equals k ΔT / L.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work"
"$exe" run "$scenario" -o "$work" --quiet --no-figures
/usr/bin/python3 - "$work" "$(dirname "$exe")/python" <<'PY'
import csv, json, os, sys, xml.etree.ElementTree as ET
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from thermodem.vtk_xml import read_vtk
root = ET.parse(os.path.join(out, "series.pvd")).getroot()
sets = [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
assert len(sets) == 7, sets
for t, f in sets:
    values = [float(v) for v in read_vtk(os.path.join(out, f))[1]["temperature_C"]]
    assert len(values) == 84 * 21, len(values)
    assert all(99.999 < v < 400.001 for v in values), (f, min(values), max(values))
rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
last = rows[-1]
assert abs(float(last["flux_left_W_m2"]) - 125.0) < 0.5, last  # k ΔT / L = 3.5 * 300 / 8.4
assert abs(float(last["probe_centre_C"]) - 250.0) < 0.5, last
s = json.load(open(os.path.join(out, "summary.json")))
assert s["kind"] == "thermal" and s["lattice"] == "D2Q5" and s["tau_min"] == 1.0, s
print("thermal outputs: ok; steady flux", last["flux_left_W_m2"], "W/m2")
PY
