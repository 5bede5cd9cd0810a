#!/usr/bin/env bash
# The paper's Table 3 on one trial: all 16 combinations of the four mods (original REA, each mod
# alone, pairs, triples, all four), per-segment marker RMS (mm), hindfoot, pelvis residuals and
# time, as markdown on stdout and CSV in OUT/table3.csv.
# Runs build/ (BUILD_DIR=dir: another; AVX2/FMA where this machine runs them: REA_AVX2 in
# CMakeLists.txt; REA_AVX2=OFF or ON in the environment configures it so first).
#   scripts/rea-table3.sh [CONFIG] [OUT]    (default config/rea_walking_subject01.yaml, out/table3)
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-config/rea_walking_subject01.yaml}"
out="${2:-out/table3}"
bin="${BUILD_DIR:-build}"
flags=()
[ -z "${REA_AVX2:-}" ] || flags=(-DREA_AVX2="$REA_AVX2")
cmake -S . -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release "${flags[@]}" >/dev/null
cmake --build "$bin" -j "$(nproc)" --target rea_calibrate >/dev/null
mkdir -p "$out"
groups="pelvis thigh shank foot hindfoot arm trunk leg all"
csv="$out/table3.csv"
echo "mods,$(echo $groups | tr ' ' ','),residual_force_N,residual_moment_Nm,iterations,time_s" >"$csv"
echo "| mods | $(echo $groups | sed 's/ / | /g') | max residual N / N·m | iterations | time s |"
echo "|---|$(for g in $groups; do printf -- '---|'; done)---|---|---|"
for mods in none 1 2 3 4 12 13 14 23 24 34 123 124 134 234 1234; do
  dir="$out/mods-$mods"
  "$bin/rea_calibrate" --config "$config" --mods "$mods" --out "$dir" >"$out/mods-$mods.log" 2>&1 || {
    echo "| $mods | failed: see $out/mods-$mods.log |"; continue; }
  s="$dir/summary.json"
  # summary.json's top-level keys sit two spaces in, the rms_mm object one per line below.
  rms=$(awk '/^  "rms_mm": [{]/ {f = 1; next} f && /^  [}]/ {f = 0} f {print}' "$s" | tr -d '\n')
  vals=""
  for g in $groups; do
    v=$(echo "$rms" | sed -n "s/.*\"$g\": \([0-9.na]*\).*/\1/p")
    vals="$vals $(printf '%.1f' "${v:-nan}")"
  done
  f=$(sed -n 's/^  "residual_max_force_N": \([^,]*\),/\1/p' "$s")
  m=$(sed -n 's/^  "residual_max_moment_Nm": \([^,]*\),/\1/p' "$s")
  it=$(sed -n 's/^  "iterations": \([^,]*\),/\1/p' "$s")
  t=$(sed -n 's/^  "wall_time_s": \([^,]*\),/\1/p' "$s")
  echo "$mods,$(echo $vals | tr ' ' ','),$f,$m,$it,$t" >>"$csv"
  echo "| $mods | $(echo $vals | sed 's/ / | /g') | $f / $m | $it | $t |"
done
echo "CSV: $csv"
