#!/usr/bin/env bash
# Configures and builds thermodem. Usage: tools/build.sh [release|asan]  (default release)
# release: -O3 with assertions kept (the project's build type for physics tests)
# asan:    AddressSanitizer + UndefinedBehaviorSanitizer build of everything
set -euo pipefail
cd "$(dirname "$0")/.."
kind="${1:-release}"
case "$kind" in
release) type=RelWithAssert ;;
asan) type=Asan ;;
*) echo "build.sh: unknown build kind '$kind' (allowed: release, asan)" >&2; exit 2 ;;
esac
cmake -S . -B "build/$kind" -G Ninja -DCMAKE_BUILD_TYPE="$type" >/dev/null
cmake --build "build/$kind" -j "$(nproc)"
