#!/usr/bin/env bash
# Checkpoint and restart give the results of an uninterrupted run, bitwise (history.csv,
# cracks.csv, every VTK file and series.pvd):
#  1. a run stopped after half its steps (--max-steps) and resumed;
#  2. a run killed with SIGKILL mid-way (after a checkpoint) and resumed;
#  3. a run interrupted with SIGINT: exit code 4, outputs written, and it resumes.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
run() { "$exe" run "$scenario" --quiet --no-figures --threads 1 "$@"; }
same() {
    for f in "$work/full/"*.vtu "$work/full/series.pvd" "$work/full/history.csv" "$work/full/cracks.csv"; do
        cmp "$f" "$1/$(basename "$f")" || { echo "$1: $(basename "$f") differs" >&2; exit 1; }
    done
}
wait_for_checkpoint() { # pid dir
    for _ in $(seq 1 600); do
        [ -e "$2/checkpoint.h5" ] && return 0
        kill -0 "$1" 2>/dev/null || { echo "the run ended before its first checkpoint" >&2; exit 1; }
        sleep 0.01
    done
    echo "no checkpoint appeared" >&2; exit 1
}
run -o "$work/full"
steps=$(grep -m1 '^steps' "$scenario" | tr -dc 0-9)

run -o "$work/half" --max-steps $((steps / 2)) && { echo "--max-steps did not stop the run" >&2; exit 1; } || rc=$?
[ "$rc" -eq 4 ] || { echo "--max-steps exit code $rc, expected 4" >&2; exit 1; }
run -o "$work/half" --resume
same "$work/half"

"$exe" run "$scenario" --quiet --no-figures --threads 1 -o "$work/killed" & pid=$! # $! must be thermodem itself
wait_for_checkpoint $pid "$work/killed"
kill -KILL $pid; wait $pid 2>/dev/null || true
[ ! -e "$work/killed/summary.json" ] || { echo "the kill came too late (the run had finished)" >&2; exit 1; }
run -o "$work/killed" --resume
same "$work/killed"

"$exe" run "$scenario" --quiet --no-figures --threads 1 -o "$work/interrupted" & pid=$!
wait_for_checkpoint $pid "$work/interrupted"
kill -INT $pid; rc=0; wait $pid || rc=$?
[ "$rc" -eq 4 ] || { echo "SIGINT exit code $rc, expected 4" >&2; exit 1; }
grep -q '"stop_reason": "interrupted"' "$work/interrupted/summary.json"
run -o "$work/interrupted" --resume
same "$work/interrupted"
# resuming where no run was, or with another scenario file, is bad input (exit 2)
msg=$(run -o "$work/none" --resume 2>&1) && exit 1 || rc=$?
[ "$rc" -eq 2 ] && [[ "$msg" == *"no checkpoint to resume from"* ]] || { echo "resume without a run: $rc $msg" >&2; exit 1; }
{ cat "$scenario"; echo '# edited'; } > "$work/changed.toml"
msg=$("$exe" run "$work/changed.toml" -o "$work/interrupted" --resume --quiet 2>&1) && exit 1 || rc=$?
[ "$rc" -eq 2 ] && [[ "$msg" == *"written for another version of the scenario file"* ]] || { echo "changed scenario: $rc $msg" >&2; exit 1; }
[ -e "$work/interrupted/summary.json" ] || { echo "a refused resume damaged the run folder" >&2; exit 1; }
# an output folder that cannot be created is bad input too, and nothing is written
touch "$work/a_file"
msg=$(run -o "$work/a_file" 2>&1) && exit 1 || rc=$?
[ "$rc" -eq 2 ] && [[ "$msg" == *"cannot create the output folder: Not a directory"* ]] || { echo "unwritable folder: $rc $msg" >&2; exit 1; }
echo "resume: ok; --max-steps, SIGKILL and SIGINT runs resumed to the uninterrupted results"
