#!/usr/bin/env bash
# Configures and builds thermodem. Usage: tools/build.sh [release|asan|tsan|fuzz]
# release: -O3 with assertions kept (the project's build type for physics tests; default)
# asan:    AddressSanitizer + UndefinedBehaviorSanitizer build of everything
# tsan:    ThreadSanitizer build with clang (run tests with
#          OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so, see docs/reliability.md)
# fuzz:    libFuzzer targets (fuzz/) with ASan + UBSan, clang
set -euo pipefail
cd "$(dirname "$0")/.."
kind="${1:-release}"
case "$kind" in
release) type=RelWithAssert ;;
asan) type=Asan ;;
tsan) type=Tsan ;;
fuzz) type=Fuzz ;;
*) echo "build.sh: unknown build kind '$kind' (allowed: release, asan, tsan, fuzz)" >&2; exit 2 ;;
esac
compilers=()
if [ "$kind" = tsan ] || [ "$kind" = fuzz ]; then
    compilers=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
fi
cmake -S . -B "build/$kind" -G Ninja -DCMAKE_BUILD_TYPE="$type" "${compilers[@]}" >/dev/null
cmake --build "build/$kind" -j "$(nproc)"
