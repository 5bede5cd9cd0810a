#!/usr/bin/env bash
# The REA's speed on one walking cycle (OpenSim example subject01, config/rea_walking_subject01.yaml),
# from the IK result to the converged solution: the original REA (58 variables) and the enhanced
# REA with all four mods, RUNS times each (default 3), alternating. Each solve runs until Ceres's
# own tolerances end it (the config's solver tolerances; --max-iterations 500 lifts the
# config's iteration cap), and the table shows how it ended. Prints each run's solver wall
# time (summary.json), the process's wall time, iterations (the warm start's not included),
# normal-equation time per iteration and its share, then the medians and the ratio
# enhanced / original. Needs the scale and IK
# outputs (scripts/run-shared-trials.sh; run first if missing). Times build/ (BUILD_DIR=dir:
# another), whose REA_AVX2 (CMakeLists.txt) is AUTO unless set: AVX2/FMA where this machine runs
# them; REA_AVX2=OFF (or ON) in the environment configures it so first.
#   scripts/bench-rea.sh [RUNS] [CONFIG]
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-3}"
config="${2:-config/rea_walking_subject01.yaml}"
flags=()
[ -z "${REA_AVX2:-}" ] || flags=(-DREA_AVX2="$REA_AVX2")
bin="${BUILD_DIR:-build}"
cmake -S . -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release "${flags[@]}" >/dev/null
cmake --build "$bin" -j "$(nproc)" --target rea_calibrate rea_scale rea_ik >/dev/null
avx2=$(sed -n 's/^REA_USE_AVX2:INTERNAL=//p' "$bin/CMakeCache.txt")
echo "timing $bin/rea_calibrate (AVX2/FMA ${avx2:-OFF}) on $config"
[ -f out/ik/subject01_walk1_ik.mot ] || scripts/run-shared-trials.sh >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
field() { sed -n "s/^  \"$2\": \\([^,]*\\),*$/\\1/p" "$1/summary.json"; }
median() { sort -g | awk '{a[NR]=$1} END {if (NR % 2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
printf "%-9s %3s %10s %10s %6s %14s %7s %8s  %s\n" mods run solver_s process_s iters jac_s_per_iter share all_mm termination
for ((i = 1; i <= runs; i++)); do
  for mods in 0 1234; do
    out="$tmp/$mods-$i"
    start=$(date +%s.%N)
    "$bin/rea_calibrate" --config "$config" --mods "$mods" --out "$out" --max-iterations 500 \
      >"$tmp/log" 2>&1 || {
      tail -n 20 "$tmp/log"; exit 1; }
    end=$(date +%s.%N)
    wall=$(echo "$end - $start" | bc -l)
    all=$(awk '/^  "rms_mm": [{]/ {f = 1; next} f && /^  [}]/ {f = 0} f && /"all":/ {v = $2; gsub(/[^0-9.eE+-]/, "", v); print v}' "$out/summary.json")
    printf "%-9s %3d %10.2f %10.2f %6s %14s %7s %8s  %s\n" "$mods" "$i" "$(field "$out" wall_time_s)" "$wall" \
      "$(field "$out" iterations)" "$(field "$out" jacobian_s_per_iteration)" \
      "$(field "$out" jacobian_share_of_wall_time)" "$all" "$(field "$out" termination | cut -c1-40)"
    echo "$mods $(field "$out" wall_time_s) $wall" >>"$tmp/times"
  done
done
for mods in 0 1234; do
  s=$(awk -v m="$mods" '$1 == m {print $2}' "$tmp/times" | median)
  p=$(awk -v m="$mods" '$1 == m {print $3}' "$tmp/times" | median)
  printf "median, mods %-5s solver %.2f s, process %.2f s\n" "$mods" "$s" "$p"
done
paste <(awk '$1 == 1234 {print $2}' "$tmp/times") <(awk '$1 == 0 {print $2}' "$tmp/times") |
  awk '{print $1 / $2}' | median | xargs printf "median ratio enhanced / original (solver time, pair by pair): %.2f\n"
