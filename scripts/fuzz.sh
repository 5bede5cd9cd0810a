#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (clang from Debian, AddressSanitizer + UBSan on): C3D, TRC,
# MOT/STO, ExternalLoads XML, URDF, marker-set YAML and run-config YAML. Seed corpora are made
# by the project: its writers (fuzz/make_seeds) plus its shipped models, marker sets, configs and
# C3D fixtures. Each target runs SECONDS (default 60); crashes land in build-fuzz/findings/<target>/
# and the script fails. Turn each finding into a regression test (tests/test_fuzz_regressions.cpp).
#   scripts/fuzz.sh [SECONDS]          (BUILD_DIR=dir to build elsewhere; default build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
scripts/install-deps.sh
scripts/install-clang.sh
build="${BUILD_DIR:-build-fuzz}"
targets=(fuzz_c3d fuzz_trc fuzz_storage fuzz_external_loads fuzz_urdf fuzz_marker_set fuzz_config)
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DREA_FUZZ=ON -DREA_WERROR=OFF -DREA_BUILD_TESTS=OFF -DREA_BUILD_BENCH=OFF >/dev/null
nice -n 10 cmake --build "$build" -j "$(nproc)" --target "${targets[@]}" make_seeds

corpus="$build/corpus"
rm -rf "$corpus"
"$build/make_seeds" "$corpus"
mkdir -p "$corpus"/{c3d,urdf,marker_set,config}
cp tests/fixtures/c3d/*.c3d tests/fixtures/lab2/*.c3d "$corpus/c3d/" 2>/dev/null || true
cp models/*.urdf tests/urdf/*.urdf tests/urdf/bad/*.urdf "$corpus/urdf/"
cp models/*_markers.yaml "$corpus/marker_set/"
cp config/*.yaml "$corpus/config/"

export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp"
status=0
summary=""
for t in "${targets[@]}"; do
  name="${t#fuzz_}"
  seeds="$corpus/$name"
  work="$build/work/$name"
  findings="$build/findings/$name"
  mkdir -p "$work" "$findings"
  log="$build/$t.log"
  # Each input: at most 10 s and 2 GB; inputs up to 1 MB (a C3D of a short trial).
  if "$build/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=1048576 \
      -artifact_prefix="$findings/" -print_final_stats=1 "$work" "$seeds" >"$log" 2>&1; then
    result="no crash"
  else
    result="FINDING (see $findings, $log)"
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  summary+=$(printf '%-22s %10s executions in %4ss: %s' "$t" "$runs" "$seconds" "$result")$'\n'
done
printf '%s' "$summary"
exit $status
