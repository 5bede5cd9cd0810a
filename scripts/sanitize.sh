#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of the whole project with clang (Debian's),
# then the whole ctest suite on it, hostile-input tests included. Any sanitizer report fails
# the test that triggered it. Installs clang and its runtime libraries when missing.
#   scripts/sanitize.sh        (BUILD_DIR=dir to build elsewhere; default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/install-clang.sh
build="${BUILD_DIR:-build-asan}"
# Warnings are the GCC build's job (scripts/test.sh); clang's differ, so no -Werror here.
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DREA_SANITIZE=ON -DREA_WERROR=OFF -DREA_BUILD_BENCH=OFF >/dev/null
nice -n 10 cmake --build "$build" -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp"  # urdfdom's own leak on parse failure
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 1800
