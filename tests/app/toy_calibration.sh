#!/usr/bin/env bash
# `thermodem calibrate` recovers known micro-parameters: the toy compression and Brazilian
# tests (tests/app/toy_*.toml, ~100 grains each) are run at known parameters (M_n = 5 GPa with
# M_t tied, ε_th = 0.004), their E and σt become the targets, and a calibration started 60% and
# 25% off must return within 5% of the known values. Then the first three evaluations are
# repeated: the fit history is identical (deterministic runs and optimiser).
set -euo pipefail
exe=$1 app_dir=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
"$exe" run "$app_dir/toy_ucs.toml" -o "$work/known_ucs" --quiet --no-figures --threads 1
"$exe" run "$app_dir/toy_brazilian.toml" -o "$work/known_brazilian" --quiet --no-figures --threads 1
read -r E ST < <(/usr/bin/python3 -c "
import json
u = json.load(open('$work/known_ucs/summary.json')); b = json.load(open('$work/known_brazilian/summary.json'))
print(repr(u['youngs_modulus_Pa']), repr(b['tensile_strength_Pa']))")
write_calibration() { # $1: file, $2: max evaluations
  cat > "$1" <<TOML
[calibration]
compression_scenario = "$app_dir/toy_ucs.toml"
brazilian_scenario = "$app_dir/toy_brazilian.toml"
material = "rock"
max_evaluations = $2
tolerance = 0.005

[target]
youngs_modulus_Pa = $E
tensile_strength_Pa = $ST

[[parameter]]
key = "bond_normal_modulus_Pa"
tied = ["bond_tangential_modulus_Pa"]
initial = 8e9
min = 1e9
max = 5e10

[[parameter]]
key = "bond_strain_threshold"
initial = 0.003
min = 1e-4
max = 0.05
TOML
}
write_calibration "$work/toy.toml" 60
"$exe" calibrate "$work/toy.toml" -o "$work/fit" --quiet
for f in fit_history.csv fit_history.png best_material.toml calibration.json calibration.log \
         runs/eval_001/compression/summary.json runs/eval_001/brazilian/summary.json; do
  [ -s "$work/fit/$f" ] || { echo "missing $f" >&2; exit 1; }
done
/usr/bin/python3 - "$work/fit" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
c = json.load(open(os.path.join(out, "calibration.json")))
assert c["stop_reason"] == "tolerance", c["stop_reason"]
p = c["parameters"]
mn, eth = p["bond_normal_modulus_Pa"], p["bond_strain_threshold"]
print(f"recovered M_n = {mn:.4g} Pa (known 5e9), eps_th = {eth:.4g} (known 0.004) "
      f"in {c['evaluations']} evaluations")
assert abs(mn / 5e9 - 1) < 0.05, mn
assert abs(eth / 0.004 - 1) < 0.05, eth
rows = list(csv.DictReader(open(os.path.join(out, "fit_history.csv"))))
assert len(rows) == c["evaluations"], len(rows)
snippet = open(os.path.join(out, "best_material.toml")).read()
assert "[[material]]" in snippet and "bond_strain_threshold" in snippet, snippet
# The snippet holds the best values; the tied M_t keeps its base ratio (1) to M_n.
values = dict(l.split(" = ") for l in snippet.splitlines() if " = " in l and not l.startswith("#"))
assert abs(float(values["bond_normal_modulus_Pa"]) / mn - 1) < 1e-9, values
assert float(values["bond_tangential_modulus_Pa"]) == float(values["bond_normal_modulus_Pa"]), values
PY
write_calibration "$work/toy3.toml" 3
"$exe" calibrate "$work/toy3.toml" -o "$work/fit3" --quiet --no-figures
cmp <(head -4 "$work/fit/fit_history.csv" | cut -d, -f1-6) <(head -4 "$work/fit3/fit_history.csv" | cut -d, -f1-6) \
  || { echo "the same calibration gave another fit history" >&2; exit 1; }
echo "toy calibration: ok"
