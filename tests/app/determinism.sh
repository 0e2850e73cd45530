#!/usr/bin/env bash
# The same scenario run with 1 and with 2 threads must give byte-identical history.csv and
# cracks.csv (per-interaction forces gathered per grain in a fixed order, no atomics).
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$exe" run "$scenario" -o "$work/t1" --threads 1 --quiet --no-figures
"$exe" run "$scenario" -o "$work/t2" --threads 2 --quiet --no-figures
cmp "$work/t1/history.csv" "$work/t2/history.csv"
cmp "$work/t1/cracks.csv" "$work/t2/cracks.csv"
cracks=$(($(wc -l < "$work/t1/cracks.csv") - 1))
if [ "$cracks" -lt 5 ]; then echo "determinism: only $cracks cracks; the test needs a run with breakage" >&2; exit 1; fi
echo "determinism: history.csv and cracks.csv identical at 1 and 2 threads ($cracks cracks)"
