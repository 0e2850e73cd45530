#!/usr/bin/env bash
# A coupled run (tests/app/small_coupled.toml: lattice, heterogeneous grains, cracks) killed
# with SIGKILL, or interrupted with SIGINT (exit 4), after its first checkpoint resumes to the
# results of an uninterrupted run bitwise: history.csv, profiles.csv, cracks.csv, every
# grains/cracks .vtu and temperature .vti file, and series.pvd.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
run() { "$exe" run "$scenario" --quiet --no-figures --threads 1 "$@"; }
same() {
    for f in "$work/full/"*.vtu "$work/full/"*.vti "$work/full/series.pvd" "$work/full/history.csv" \
             "$work/full/profiles.csv" "$work/full/cracks.csv"; do
        cmp "$f" "$1/$(basename "$f")" || { echo "$1: $(basename "$f") differs" >&2; exit 1; }
    done
}
wait_for_checkpoint() { # pid dir
    for _ in $(seq 1 1000); do
        [ -e "$2/checkpoint.h5" ] && return 0
        kill -0 "$1" 2>/dev/null || { echo "the run ended before its first checkpoint" >&2; exit 1; }
        sleep 0.005
    done
    echo "no checkpoint appeared" >&2; exit 1
}
run -o "$work/full"

"$exe" run "$scenario" --quiet --no-figures --threads 1 -o "$work/killed" & pid=$!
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
echo "coupled resume: ok; SIGKILL and SIGINT runs resumed to the uninterrupted results"
