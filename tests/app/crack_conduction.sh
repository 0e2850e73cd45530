#!/usr/bin/env bash
# Heat across cracks in a coupled run (tests/app/small_coupled.toml, docs/model.md "Heat across
# cracks"), [thermal.cracks] conduction = "gap" (the default) against "intact":
#  - a specimen that does not crack (bond thresholds ×100) gives byte-identical outputs both
#    ways: the lattice steps exactly as without the model;
#  - the specimen that cracks: identical up to the increment of its first crack (a crack
#    resists from the next lattice advance on), then the lattice temperatures differ; the gap
#    run's summary counts the lattice faces that resisted, the intact run's none;
# (Resuming with cracks that resist: coupled_resume and interrupt_points run small_coupled and
# small_borehole, which crack, with the default "gap", and compare bitwise.)
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
with_conduction() { # SCENARIO CONDUCTION OUT.toml
    cp "$1" "$3"
    printf '\n[thermal.cracks]\nconduction = "%s"\n' "$2" >> "$3"
}
sed 's/^bond_strain_threshold = 1.5e-3/bond_strain_threshold = 0.15/' "$scenario" > "$work/strong.toml"
grep -q "bond_strain_threshold = 0.15" "$work/strong.toml"
for c in gap intact; do
    with_conduction "$work/strong.toml" $c "$work/strong_$c.toml"
    with_conduction "$scenario" $c "$work/cracking_$c.toml"
    "$exe" run "$work/strong_$c.toml" -o "$work/strong_$c" --quiet --no-figures
    "$exe" run "$work/cracking_$c.toml" -o "$work/cracking_$c" --quiet --no-figures
done
for f in history.csv profiles.csv cracks.csv series.pvd $(cd "$work/strong_gap" && ls *.vtu *.vti); do
    cmp "$work/strong_gap/$f" "$work/strong_intact/$f"
done
/usr/bin/python3 - "$work" <<'PY'
import csv, json, os, sys
work = sys.argv[1]
def rows(run, f): return list(csv.DictReader(open(os.path.join(work, run, f))))
def summary(run): return json.load(open(os.path.join(work, run, "summary.json")))
strong = summary("strong_gap")
assert strong["bonds_broken"] == 0, strong["bonds_broken"]
assert strong["thermal"]["cracks"] == {"conduction": "gap", "gap_conductivity_W_mK": 0.026,
                                       "contact_conductance_W_m2K": None,
                                       "resisting_faces": 0}, strong["thermal"]["cracks"]
gap, intact = rows("cracking_gap", "history.csv"), rows("cracking_intact", "history.csv")
first = next(i for i, r in enumerate(intact) if int(r["cracks_tensile"]) + int(r["cracks_shear"]) > 0)
assert gap[: first + 1] == intact[: first + 1], "the runs differ before a crack could resist"
assert any(g["temperature_mean_C"] != i["temperature_mean_C"] for g, i in zip(gap, intact)), \
    "an open crack changed no grain temperature"
sg, si = summary("cracking_gap"), summary("cracking_intact")
assert sg["thermal"]["cracks"]["resisting_faces"] > 0, sg["thermal"]["cracks"]
assert si["thermal"]["cracks"]["resisting_faces"] == 0, si["thermal"]["cracks"]
assert si["thermal"]["cracks"]["conduction"] == "intact"
print(f"first crack in increment {first}; gap run: {sg['bonds_broken']} broken bonds, "
      f"{sg['thermal']['cracks']['resisting_faces']} resisting faces; intact run: "
      f"{si['bonds_broken']} broken bonds")
PY
