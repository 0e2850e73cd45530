#!/usr/bin/env bash
# The thermal-shock example (examples/thermal_shock, docs/validation.md "Thermal shock") through
# `thermodem sweep` and `python3 -m thermodem.thermal_shock_report`, at ΔT = 50 and 200 °C:
#  - ΔT = 50 °C breaks no bond (the onset is between 100 and 125 °C; at 100 °C a bond breaks in
#    a whole increment and none in its halves, too close to call for a test);
#  - ΔT = 200 °C cracks the skin under the quenched edge (every crack tensile, as the cooled
#    skin is pulled along the edge), with edge cracks that run at least 3 grains deep from it;
#  - the report writes edge_cracks.csv and thermal_shock.png.
set -euo pipefail
exe=$1 sweep=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$exe" sweep "$sweep" -o "$work/sweep" --jobs 2 --quiet
PYTHONPATH="$(dirname "$exe")/python" /usr/bin/python3 -m thermodem.thermal_shock_report "$work/sweep"
[ -s "$work/sweep/thermal_shock.png" ]
/usr/bin/python3 - "$work/sweep" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
rows = {float(r["delta_T_C"]): r for r in csv.DictReader(open(os.path.join(out, "edge_cracks.csv")))}
assert set(rows) == {50.0, 200.0}, rows.keys()
low, high = rows[50.0], rows[200.0]
assert int(low["broken_bonds"]) == 0, low
assert float(high["skin_damage_per_cm"]) >= 1.5, high
assert int(high["edge_cracks"]) >= 1, high
d = json.load(open(os.path.join(out, "runs", high["run"], "summary.json")))
assert float(high["max_depth_m"]) >= 3 * d["grain_size"]["mean_m"], (high, d["grain_size"])
assert d["cracks_shear"] == 0 and d["cracks_tensile"] == int(high["broken_bonds"]), d
assert d["thermal"]["cracks"]["conduction"] == "gap", d["thermal"]["cracks"]
print(f"thermal shock: ΔT 200 °C {high['broken_bonds']} bonds, {high['edge_cracks']} edge "
      f"cracks to {1e3 * float(high['max_depth_m']):.1f} mm; ΔT 50 °C none")
PY
