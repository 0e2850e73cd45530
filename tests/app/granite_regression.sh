#!/usr/bin/env bash
# Regression guard of the calibrated granite: the compression test at the calibration
# resolution must give E and the peak stress within 5% of the recorded values
# (tests/app/granite_regression_values.txt, which says how to re-record them).
set -euo pipefail
exe=$1 scenario=$2 work=$3
values="$(dirname "$0")/granite_regression_values.txt"
rm -rf "$work"
"$exe" run "$scenario" -o "$work" --quiet --no-figures --threads 1
/usr/bin/python3 - "$work/summary.json" "$values" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
recorded = dict(l.split() for l in open(sys.argv[2]) if l.strip() and not l.startswith("#"))
for key, value in recorded.items():
    got, want = s[key], float(value)
    print(f"{key}: {got:.6g} (recorded {want:.6g}, {100 * (got / want - 1):+.2f}%)")
    assert abs(got / want - 1) < 0.05, key
assert s["test"] == "uniaxial_compression" and s["cracks_tensile"] + s["cracks_shear"] > 0, s
PY
