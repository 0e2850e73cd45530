#!/usr/bin/env bash
# cmake --install BUILD into a fresh prefix, then: the installed program runs a scenario and
# makes its figures with the installed Python package (found relative to the program, not the
# source tree); the installed package imports from the prefix; a C++ program built against the
# installed CMake package gives the CLI's history.csv bitwise.
# Usage: install.sh BUILD WORK SOURCE
set -euo pipefail
build=$1 work=$2 src=$3
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
scenario=$src/tests/app/toy_ucs.toml
cp "$scenario" "$work/toy_ucs.toml" # away from the source tree
# no source tree nor build tree on any path the program could use
env -u PYTHONPATH "$prefix/bin/thermodem" run "$work/toy_ucs.toml" -o "$work/cli" --quiet --threads 1
ls "$work/cli"/*.png > /dev/null || { echo "the installed program made no figures" >&2; exit 1; }
py=$(ls -d "$prefix"/lib/python3/dist-packages)
PYTHONPATH=$py /usr/bin/python3 -c "
import thermodem, sys
assert thermodem.__file__.startswith('$prefix'), thermodem.__file__
assert thermodem.program_path() == '$(realpath "$prefix")/bin/thermodem', thermodem.program_path()
r = thermodem.read_run('$work/cli'); assert r.finished and len(r.history) > 2
"
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_TYPE=Release > "$work/consumer.log"
cmake --build "$work/consumer" >> "$work/consumer.log"
"$work/consumer/consumer" "$work/toy_ucs.toml" "$work/api"
cmp "$work/cli/history.csv" "$work/api/history.csv"
cmp "$work/cli/cracks.csv" "$work/api/cracks.csv"
echo "install: program, Python package and CMake package work from $prefix"
