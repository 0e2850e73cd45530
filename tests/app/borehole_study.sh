#!/usr/bin/env bash
# The reduced-resolution borehole study (paper §4.3): `thermodem study borehole` on
# tests/app/borehole_{homogeneous,heterogeneous}_test.toml with one heterogeneous seed: the
# 1 cm examples (examples/borehole_*_small.toml) heated to 230 °C instead of 320 °C in 5 °C
# base increments instead of 2.5 °C (the files say why this decides nothing asserted here).
# Asserts what the paper found and we reproduce at this resolution (docs/validation.md):
#  - the first macro-crack starts in the outer fifth of the half-width and runs inward to the
#    borehole, in both specimens;
#  - the heterogeneous critical borehole temperature is below the homogeneous one;
#  - the bond force across the section grows with the distance from the centre;
# and the outputs: cracks carry the thermal time and the wall temperature of their
# increment, the section forces start at zero (stress-free reference), the figures exist.
# A scenario without a heated borehole is refused with exit code 2 before anything runs.
set -euo pipefail
exe=$1 app=$2 work=$3
examples=$app/../../examples
rm -rf "$work"
mkdir -p "$work"
set +e
"$exe" study borehole "$examples/heat_fixed_temperature.toml" \
    "$app/borehole_heterogeneous_test.toml" -o "$work/refused" --quiet 2> "$work/refused.err"
rc=$?
set -e
[ $rc -eq 2 ] || { echo "a study without a borehole exited $rc, expected 2" >&2; exit 1; }
grep -q "heated borehole" "$work/refused.err" || { cat "$work/refused.err"; exit 1; }
[ ! -e "$work/refused" ] || { echo "the refused study created its folder" >&2; exit 1; }

"$exe" study borehole "$app/borehole_homogeneous_test.toml" \
    "$app/borehole_heterogeneous_test.toml" --seeds 1 --jobs 2 -o "$work/study" --quiet
/usr/bin/python3 - "$work/study" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
study = json.load(open(os.path.join(out, "study.json")))
found = {f["finding"]: f for f in study["findings"]}
failures = []
for key in ("edge_first_macro_crack", "heterogeneous_critical_temperature_lower",
            "section_force_grows_with_distance"):
    if not found[key]["holds"]:
        failures.append(f"{key}: {found[key]['ours']}")
for run in ("homogeneous", "heterogeneous_seed1"):
    s = json.load(open(os.path.join(out, "runs", run, "summary.json")))
    m = s["first_macro_crack"]
    if m is None or m["initiation_edge_fraction"] < 0.8 or not m["reaches_borehole"]:
        failures.append(f"{run}: first macro-crack {m}")
    end = s["simulated_time_s"]
    hist = list(csv.DictReader(open(os.path.join(out, "runs", run, "history.csv"))))
    wall = {float(r["time_s"]): float(r["borehole_temperature_C"]) for r in hist}
    for c in csv.DictReader(open(os.path.join(out, "runs", run, "cracks.csv"))):
        t, T = float(c["time_s"]), float(c["borehole_temperature_C"])
        # the thermal time of an increment (not the DEM clock) and the wall temperature then
        if t not in wall or abs(wall[t] - T) > 1e-9 or abs(T - (20 + 0.0166667 * t)) > 1e-6:
            failures.append(f"{run}: crack at t = {t} s, wall {T} °C is no increment's")
            break
        if t > end + 1e-9:
            failures.append(f"{run}: crack time {t} s after the end {end} s")
            break
    section = [r for r in csv.DictReader(open(os.path.join(out, "runs", run, "section_forces.csv")))
               if r["increment"] == "0"]
    if not section or max(max(abs(float(r["bond_normal_force_N"])),
                              abs(float(r["contact_normal_force_N"]))) for r in section) > 1e-6:
        failures.append(f"{run}: the section is not force-free at the start")
    contacts = [float(r["contact_normal_force_N"])
                for r in csv.DictReader(open(os.path.join(out, "runs", run, "section_forces.csv")))]
    if max(contacts) > 0.0 or min(contacts) >= 0.0:
        failures.append(f"{run}: contact forces across the section must push (< 0), and some do")
for name in ("study_sheet.png", "fig15_broken_bonds.png", "fig16_section_forces.png",
             "report.md", "broken_bonds_vs_borehole_temperature.csv",
             "section_forces_before_cracking.csv", "snapshots_heterogeneous_seed1.png"):
    if not os.path.getsize(os.path.join(out, name)):
        failures.append(f"{name} is empty")
tc = {r: study["runs"][r]["critical_borehole_temperature_C"] for r in study["runs"]}
print("critical borehole temperatures:", tc)
if failures:
    sys.exit("\n".join(failures))
PY
