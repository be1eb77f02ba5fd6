#!/usr/bin/env bash
# ASan + UBSan build of the whole test suite: configures BUILD (default build-asan) with
# g++ and -fsanitize=address,undefined, builds everything but the benchmarks, and runs ctest.
# Any sanitizer report fails the test that triggered it (UBSan does not recover). Extra arguments
# go to ctest, e.g. `tools/scripts/sanitize.sh -L unit`.
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/scripts/install_deps.sh
build=${BUILD:-build-asan}
jobs=${JOBS:-$(nproc)}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPERIBEAM_BUILD_BENCHMARKS=OFF \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined"
fi
cmake --build "$build" -j "$jobs"
# Leaks are checked too; suppressions cover only third-party libraries' one-time allocations.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tools/scripts/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
# The tests that render (Figures, Outputs; Regression runs scenes with figures) load Mesa's GL driver, which is dlclose'd at exit: its
# one-time allocations then show up as leaks from "<unknown module>" that no suppression can name.
# They run with leak checking off; every other ASan and UBSan check stays on for them.
status=0
ctest --output-on-failure -j "$jobs" --timeout 1500 -E '^(Figures|Outputs|Regression)\.' "$@" || status=1
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --output-on-failure -j "$jobs" --timeout 1500 -R '^(Figures|Outputs|Regression)\.' "$@" || status=1
exit $status
