#!/usr/bin/env bash
# The REA on every shared trial from one "new lab" default config (config/new_lab.yaml; its
# copies in config/new_lab/ differ only in files, axes and window): rea_scale for each trial's
# model (from the motion trial: a new lab need not have a static trial), then for each window the
# original REA (--mods 0) and the enhanced REA (Mods 1-4), and the shipped hand-tuned walking and
# running configs beside them. Writes docs/results/new-lab.md (scripts/results-table.py).
# Usage: scripts/new-lab-table.sh [--jobs N] [TRIAL...]   (TRIAL: a config/new_lab/ stem;
#        BUILD_DIR=dir to run another build directory, default build)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=1
if [ "${1:-}" = "--jobs" ]; then jobs=$2; shift 2; fi
case "$jobs" in ''|*[!0-9]*) echo "new-lab-table.sh: error: --jobs needs a whole number, got '$jobs'" >&2; exit 2;; esac
if [ ! -d ../shared/data ]; then echo "new-lab-table.sh: error: ../shared/data not found" >&2; exit 2; fi
build="${BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target rea_scale rea_ik rea_calibrate >/dev/null
out=out/new_lab
mkdir -p "$out"
echo "== models (rea_scale; from the motion trial, as without a static trial)"
for s in walking_subject01_motion running_subject02_motion walking_subject01 running_subject02 opencap_walking \
         treadmill_step_on stair_descent; do
  "$build"/rea_scale --config "config/scale_$s.yaml" >"$out/scale_$s.log" 2>&1 || { echo "rea_scale $s failed: $out/scale_$s.log" >&2; exit 1; }
done
# The shipped tuned configs read rea_ik's motions and refined marker sets.
for s in walking_subject01 running_subject02; do
  "$build"/rea_ik --config "config/ik_$s.yaml" >"$out/ik_$s.log" 2>&1 || { echo "rea_ik $s failed" >&2; exit 1; }
done
trials=("$@")
[ ${#trials[@]} -gt 0 ] || trials=($(ls config/new_lab/*.yaml | xargs -n1 basename | sed 's/\.yaml$//'))
run_one() {  # name variant: one rea_calibrate run, its wall time beside its summary
  local name=$1 variant=$2 cfg=config/new_lab/$1.yaml dir=$out/$1/$2 args=()
  case $variant in
    original) args=(--mods 0) ;;
    tuned) cfg=config/rea_${name%_tuned}.yaml; dir=$out/$name ;;
  esac
  rm -rf "$dir"; mkdir -p "$(dirname "$dir")"
  local t0 t1 rc=0
  t0=$(date +%s.%N)
  "$build"/rea_calibrate --config "$cfg" --out "$dir" "${args[@]}" >"$dir.log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  mkdir -p "$dir"
  printf '{"exit_status": %d, "wall_s": %.2f, "config": "%s"}\n' "$rc" "$(echo "$t1 - $t0" | bc)" "$cfg" >"$dir.run.json"
  echo "$name $variant: exit $rc, $(printf '%.0f' "$(echo "$t1 - $t0" | bc)") s"
}
export -f run_one
export out build
echo "== REA runs ($jobs at a time)"
{
  for t in "${trials[@]}"; do echo "$t enhanced"; echo "$t original"; done
  if [ $# -eq 0 ]; then echo "walking_subject01_tuned tuned"; echo "running_subject02_tuned tuned"; fi
} | xargs -P "$jobs" -L 1 bash -c 'run_one "$0" "$1"'
python3 scripts/results-table.py "$out" docs/results/new-lab.md --jobs "$jobs"
echo "wrote docs/results/new-lab.md"
