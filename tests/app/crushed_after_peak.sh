#!/usr/bin/env bash
# A laboratory test whose failed specimen is crushed between the platens after its peak (the
# calibrated Voronoi granite at 1 cm, run on past the peak: stop fraction lowered to 0.3, so a
# vertex enters another core before the stop rule ends the test, near 0.5 of the peak; where
# exactly depends on the crack sequence) ends with exit code 0, stop_reason
# "crushed_after_peak", the guard's message, and complete results measured before it.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
grep -q '^\[test\]' "$scenario"
sed 's/^\[test\]$/[test]\nstop_after_peak_fraction = 0.3/' "$scenario" > "$work/scenario.toml"
"$exe" run "$work/scenario.toml" -o "$work/run" --quiet --no-figures --threads 1
/usr/bin/python3 - "$work" <<'PY'
import csv, json, os, sys
out = os.path.join(sys.argv[1], "run")
s = json.load(open(os.path.join(out, "summary.json")))
assert s["stop_reason"] == "crushed_after_peak", s["stop_reason"]
assert "enter" in s["stop_detail"], s["stop_detail"]
rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
stress = [float(r["axial_stress_Pa"]) for r in rows]
peak = max(stress)
assert abs(peak / s["peak_stress_Pa"] - 1) < 1e-12
assert stress[-1] < 0.95 * peak, (stress[-1], peak)  # it ended past the peak
assert 50e9 < s["youngs_modulus_Pa"] < 90e9, s["youngs_modulus_Pa"]
assert os.path.exists(os.path.join(out, "cracks.csv"))
print(f"crushed after the peak at {stress[-1] / peak:.2f} of {peak / 1e6:.1f} MPa: ok")
PY
