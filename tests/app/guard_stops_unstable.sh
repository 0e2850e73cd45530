#!/usr/bin/env bash
# An unstable run (time step 4x critical, forced past the check) is stopped by the guard:
# exit code 3, a diagnostic naming the step and the grain, the reason in run.log, no NaN in
# the rows written so far and no finished-looking history.csv or summary.json.
set -uo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work"
msg=$("$exe" run "$scenario" -o "$work" --quiet --no-figures 2>&1); rc=$?
[ $rc -eq 3 ] || { echo "exit code $rc, expected 3: $msg" >&2; exit 1; }
case "$msg" in *"run stopped: step "*": grain "*) ;; *) echo "unexpected message: $msg" >&2; exit 1 ;; esac
grep -q "run stopped: step " "$work/run.log" || { echo "run.log lacks the reason" >&2; exit 1; }
[ ! -e "$work/history.csv" ] && [ ! -e "$work/summary.json" ] || { echo "a finished-looking result was left" >&2; exit 1; }
if grep -qi "nan\|inf" "$work/history.csv.partial"; then echo "NaN reached the output" >&2; exit 1; fi
echo "guard: ok: $msg"
