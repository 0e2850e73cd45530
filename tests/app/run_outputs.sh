#!/usr/bin/env bash
# A run folder holds the documented files with the documented columns and keys; the VTK
# files parse as XML; nothing is left under a temporary name.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work"
"$exe" run "$scenario" -o "$work" --quiet --no-figures
for f in history.csv cracks.csv summary.json run.log series.pvd grains_000000.vtu cracks_000000.vtu; do
  [ -s "$work/$f" ] || { echo "missing $f" >&2; exit 1; }
done
if ls "$work" | grep -E '\.(partial|tmp)$'; then echo "temporary files left" >&2; exit 1; fi
head -1 "$work/cracks.csv" | grep -q '^step,time_s,x_m,y_m,mode,grain_a,grain_b' || { echo "cracks.csv header" >&2; exit 1; }
head -1 "$work/history.csv" | grep -q '^step,time_s,.*stress_yy_Pa.*axial_strain,axial_stress_Pa$' || { echo "history.csv header" >&2; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import json, sys, xml.etree.ElementTree as ET, glob, os
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
for key in ("grains", "bonds", "bonds_broken", "steps", "wall_time_s", "youngs_modulus_Pa", "peak_stress_Pa"):
    assert key in s, key
assert s["steps"] == 20000 and s["bonds_broken"] > 0, s
for vtu in glob.glob(os.path.join(out, "*.vtu")) + [os.path.join(out, "series.pvd")]:
    ET.parse(vtu)
root = ET.parse(os.path.join(out, "series.pvd")).getroot()
times = [float(d.get("timestep")) for d in root.iter("DataSet")]
assert times == sorted(times) and times[-1] > 0, times
print("run outputs: ok,", s["bonds_broken"], "bonds broken")
PY
