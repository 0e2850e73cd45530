#!/usr/bin/env bash
# Installs packages, builds the release and the ASan+UBSan trees, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
tools/setup.sh
tools/build.sh release
tools/build.sh asan
echo "== tests: release build (O3 + assertions)"
(cd build/release && ctest --output-on-failure --no-tests=error -j 2)
echo "== tests: ASan+UBSan build (unit tests)"
(cd build/asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$root/tests/lsan.supp \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --output-on-failure --no-tests=error -j 2 -L unit)
