#!/usr/bin/env bash
# A coupled run (tests/app/small_coupled.toml: lattice, heterogeneous grains, cracks) killed
# with SIGKILL, or interrupted with SIGINT (exit 4), after its first checkpoint resumes to the
# results of an uninterrupted run bitwise: history.csv, profiles.csv, cracks.csv, every
# grains/cracks .vtu and temperature .vti file, and series.pvd.
set -euo pipefail
exe=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
compared=("*.vtu" "*.vti" series.pvd history.csv profiles.csv cracks.csv)
source "$(dirname "$0")/resume_helpers.sh"

run -o "$work/full"
killed_then_resumed "$work/killed"
interrupted_then_resumed "$work/interrupted"
echo "coupled resume: ok; SIGKILL and SIGINT runs resumed to the uninterrupted results"
