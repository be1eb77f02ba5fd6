#!/usr/bin/env bash
# Fuzzes the scene parser with libFuzzer: builds tests/fuzz/fuzz_scene with clang,
# -fsanitize=fuzzer,address,undefined in BUILD (default build-fuzz), then runs it for SECONDS
# (default 120) from the seed corpus tests/fuzz/corpus. New inputs go to BUILD/corpus (not the repo);
# a crash leaves BUILD/crash-* and a non-zero exit. Needs Debian's clang (clang 14: apt package clang).
set -euo pipefail
cd "$(dirname "$0")/../.."
# clang and its OpenMP runtime are needed only here: installed on demand, not by `make test`.
PERIBEAM_EXTRA_PACKAGES="clang libomp-dev ${PERIBEAM_EXTRA_PACKAGES:-}" tools/scripts/install_deps.sh
build=${BUILD:-build-fuzz}
seconds=${SECONDS_TO_RUN:-${1:-120}}
jobs=${JOBS:-$(nproc)}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
if [[ ! -f "$build/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPERIBEAM_FUZZ=ON \
    -DPERIBEAM_BUILD_TESTS=OFF -DPERIBEAM_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
fi
cmake --build "$build" -j "$jobs" --target fuzz_scene
mkdir -p "$build/corpus"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
./tests/fuzz/fuzz_scene -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
  -dict=../tests/fuzz/scene.dict corpus ../tests/fuzz/corpus
