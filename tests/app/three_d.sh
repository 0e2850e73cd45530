#!/usr/bin/env bash
# 3D runs through the command line ([specimen] dimension = 3):
# - a bonded cubic lattice compressed along z (ucs3d_cubic.toml): Young's modulus from the
#   specimen strain within 2% of the closed form E = M_n s/(2r) + K_n/s = 1.1e11 Pa (bond and
#   face contact in parallel), Poisson's ratio below 0.005 (no lateral coupling), and the
#   Love–Weber σ_zz of the specimen within 2% of −(platen stress) (the boundary-force identity
#   of a body near equilibrium); the run folder holds its files, the VTU polyhedra and the
#   documented headers;
# - a Voronoi Brazilian disc (brazilian3d.toml) splits after its peak: its peak force P is the
#   history's largest platen force, σt = 2P/(π D t), and more than 65% of the cracks lie
#   within R/3 of the loaded diameter (that band holds 42% of the disc);
# - the figures of both folders are drawn (projected on x-z and x-y), and the 3D examples pass
#   `thermodem check`.
set -euo pipefail
exe=$1 dir=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
"$exe" check "$dir/ucs3d_cubic.toml" | grep -q "3D specimen cubic grid 3x3x6"
"$exe" run "$dir/ucs3d_cubic.toml" -o "$work/ucs" --quiet --no-figures
"$exe" run "$dir/brazilian3d.toml" -o "$work/brazilian" --quiet --no-figures
for run in ucs brazilian; do
  "$exe" figures "$work/$run" >/dev/null
  for png in test_result.png cracks.png history.png; do
    [ -s "$work/$run/$png" ] || { echo "missing $run/$png" >&2; exit 1; }
  done
done
for example in "$dir"/../../examples/3d/*.toml; do
  "$exe" check "$example" | grep -q ": ok: 3D specimen" || { echo "check $example" >&2; exit 1; }
done
for f in history.csv cracks.csv summary.json run.log series.pvd grains_000000.vtu cracks_000000.vtu checkpoint.h5; do
  [ -s "$work/ucs/$f" ] || { echo "missing $f" >&2; exit 1; }
done
if ls "$work/ucs" | grep -E '\.(partial|tmp)$'; then echo "temporary files left" >&2; exit 1; fi
head -1 "$work/brazilian/cracks.csv" | grep -q '^step,time_s,x_m,y_m,z_m,normal_x,normal_y,normal_z,area_m2,mode,grain_a,grain_b,bond$' || { echo "cracks.csv header" >&2; exit 1; }
/usr/bin/python3 - "$work" "$(dirname "$exe")/python" <<'PY'
import csv, json, math, os, sys
work = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from thermodem.vtk_xml import read_vtk

ucs = json.load(open(os.path.join(work, "ucs", "summary.json")))
expected = 1e10 * 1e-3 / (2 * 5e-5) + 1e7 / 1e-3
E, nu = ucs["youngs_modulus_Pa"], ucs["poisson_ratio"]
print(f"cubic lattice: E = {E:.5g} Pa (closed form {expected:.5g}, {E / expected - 1:+.2%}), nu = {nu:.2g}")
assert abs(E / expected - 1) < 0.02, E
assert abs(nu) < 0.005, nu
assert ucs["dimension"] == 3 and ucs["grains"] == 54 and ucs["bonds"] == 117, ucs
assert ucs["stop_reason"] == "axial_strain", ucs["stop_reason"]
rows = list(csv.DictReader(open(os.path.join(work, "ucs", "history.csv"))))
last = rows[-1]
ratio = -float(last["stress_zz_Pa"]) / float(last["axial_stress_Pa"])
print(f"Love-Weber sigma_zz / platen stress = {ratio:.4f}")
assert abs(ratio - 1) < 0.02, ratio
names = [c["name"] for c in ucs["history_columns"]]
assert names == list(rows[0].keys()), (names, list(rows[0].keys()))
_, grains = read_vtk(os.path.join(work, "ucs", "grains_000000.vtu"))
assert len(grains["grain_id"]) == 54 and len(grains["offsets"]) == 54, grains.keys()
assert set(grains["types"]) == {42}, set(grains["types"])  # VTK_POLYHEDRON

br = json.load(open(os.path.join(work, "brazilian", "summary.json")))
P, D, t = br["peak_force_N"], br["diameter_m"], br["thickness_m"]
assert br["stop_reason"] == "after_peak_stress_fraction", br["stop_reason"]
assert abs(br["tensile_strength_Pa"] - 2 * P / (math.pi * D * t)) < 1e-9 * br["tensile_strength_Pa"]
hist = list(csv.DictReader(open(os.path.join(work, "brazilian", "history.csv"))))
largest = max(0.5 * (float(r["platen_bottom_force_N"]) + float(r["platen_top_force_N"])) for r in hist)
assert abs(P - largest) < 1e-9 * largest, (P, largest)
cracks = list(csv.DictReader(open(os.path.join(work, "brazilian", "cracks.csv"))))
assert len(cracks) == br["bonds_broken"] > 0, (len(cracks), br["bonds_broken"])
R = D / 2
band = sum(abs(float(c["x_m"])) < R / 3 for c in cracks) / len(cracks)
print(f"Brazilian disc: sigma_t = {br['tensile_strength_Pa']:.4g} Pa, {len(cracks)} cracks, "
      f"{band:.0%} within R/3 of the loaded diameter")
assert band > 0.65, band
_, crack_cells = read_vtk(os.path.join(work, "brazilian", sorted(
    f for f in os.listdir(os.path.join(work, "brazilian")) if f.startswith("cracks_"))[-1]))
assert len(crack_cells["mode"]) == len(cracks), len(crack_cells["mode"])
PY
