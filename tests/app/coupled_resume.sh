#!/usr/bin/env bash
# A coupled run (tests/app/small_coupled.toml: lattice, heterogeneous grains, cracks; or
# tests/app/small_borehole.toml: a heated borehole) killed with SIGKILL, or interrupted with
# SIGINT (exit 4), after its first checkpoint resumes to the results of an uninterrupted run
# bitwise: history.csv, profiles.csv, cracks.csv, every grains/cracks .vtu and temperature .vti
# file, series.pvd, and with a borehole section_forces.csv and the borehole's summary keys.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
compared=("*.vtu" "*.vti" series.pvd history.csv profiles.csv cracks.csv)
source "$(dirname "$0")/resume_helpers.sh"

run -o "$work/full"
[ ! -e "$work/full/section_forces.csv" ] || compared+=(section_forces.csv)
killed_then_resumed "$work/killed"
interrupted_then_resumed "$work/interrupted"
if [ -e "$work/full/section_forces.csv" ]; then
    /usr/bin/python3 - "$work" <<'PY'
import json, sys
keys = ("critical_borehole_temperature_C", "first_crack", "first_macro_crack", "borehole")
full = json.load(open(f"{sys.argv[1]}/full/summary.json"))
for case in ("killed", "interrupted"):
    resumed = json.load(open(f"{sys.argv[1]}/{case}/summary.json"))
    for k in keys:
        if resumed[k] != full[k]:
            sys.exit(f"{case}: summary {k} differs: {resumed[k]} vs {full[k]}")
if not full["cracks_tensile"] + full["cracks_shear"]:
    sys.exit("the borehole run broke no bond: it tests no crack label")
PY
fi
echo "coupled resume: ok; SIGKILL and SIGINT runs resumed to the uninterrupted results"
