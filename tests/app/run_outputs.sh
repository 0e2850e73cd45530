#!/usr/bin/env bash
# A run folder holds the documented files with the documented columns and keys; the VTK
# files are binary appended, zlib-compressed VTK XML (read back with python/thermodem/vtk_xml.py: the
# platens as their own part, material names as field data); nothing is left under a
# temporary name.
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
/usr/bin/python3 - "$work" "$(dirname "$exe")/python" <<'PY'
import json, sys, xml.etree.ElementTree as ET, glob, os
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from thermodem.vtk_xml import read_vtk
s = json.load(open(os.path.join(out, "summary.json")))
for key in ("grains", "bonds", "bonds_broken", "steps", "wall_time_s", "youngs_modulus_Pa", "peak_stress_Pa"):
    assert key in s, key
assert s["steps"] == 20000 and s["bonds_broken"] > 0, s
for vtu in glob.glob(os.path.join(out, "*.vtu")):
    head, arrays = read_vtk(vtu)
    assert head.get("compressor") == "vtkZLibDataCompressor", vtu
root = ET.parse(os.path.join(out, "series.pvd")).getroot()
parts = {}
for d in root.iter("DataSet"):
    parts.setdefault(d.get("part"), []).append(d.get("file"))
assert len(parts["0"]) == len(parts["1"]) == len(parts["3"]), parts  # grains, cracks, platens
_, grains = read_vtk(os.path.join(out, parts["0"][-1]))
assert len(grains["grain_id"]) == s["grains"] and grains["material_names"] == ["rock"], grains.keys()
assert len(grains["offsets"]) == s["grains"] and grains["offsets"][-1] == len(grains["connectivity"])
_, platens = read_vtk(os.path.join(out, parts["3"][-1]))
assert platens["platen_names"] == ["bottom", "top"], platens["platen_names"]
assert len(platens["points"]) == 3 * 4 and list(platens["offsets"]) == [2, 4]
_, cracks = read_vtk(os.path.join(out, parts["1"][-1]))
assert len(cracks["mode"]) == s["bonds_broken"], (len(cracks["mode"]), s["bonds_broken"])
times = [float(d.get("timestep")) for d in root.iter("DataSet")]
assert times == sorted(times) and times[-1] > 0, times
print("run outputs: ok,", s["bonds_broken"], "bonds broken")
PY
