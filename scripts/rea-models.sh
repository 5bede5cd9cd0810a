#!/usr/bin/env bash
# The paper's Table 2 on the shared walking trial (OpenSim example subject01, one right gait
# cycle): the three back models 1BJM (one back joint), 2BJM-D (two back joints, the thoracic one
# coupled to the lumbar one) and 2BJM-I (two independent back joints), each taken through
#   rea_scale (static calibration, `back_model:` switched to the variant)
#   -> rea_ik (inverse kinematics with that model)
#   -> rea_calibrate (the enhanced REA, mods 1234),
# one variant after the other, the heavy commands under `nice -n 10`. The run configs are the
# committed config/scale_walking_subject01.yaml, config/ik_walking_subject01.yaml and
# config/rea_walking_subject01.yaml, copied per variant into out/models/<variant>/config/ with
# every path rewritten to an absolute one (data in ../shared/data, outputs under
# out/models/<variant>/{scale,ik,rea}/, the variant's prior marker set models/rea_<variant>_markers.yaml).
# Logs: out/models/<variant>/logs/{scale,ik,rea}.log. At the end prints a markdown table in the
# style of the paper's Table 2 from each variant's out/models/<variant>/rea/summary.json and
# writes the same as CSV to out/models/table2.csv. Exits non-zero, naming the step, the variant
# and the log, when any step fails. Each variant run replaces its out/models/<variant>/ whole;
# the table and CSV cover the variants of this invocation. Needs the Release build in build/
# and ../shared/data.
#
#   scripts/rea-models.sh [--max-iterations N] [--rea-config FILE] [--no-build] [VARIANT...]
#     VARIANT: 1bjm, 2bjm_d, 2bjm_i (default: all three, in that order)
#     --rea-config FILE: the REA config to generate from (default
#       config/rea_walking_subject01.yaml; e.g. config/rea_walking_subject01_registered.yaml)
#     --max-iterations N: passed to rea_calibrate (default: the config's solver.max_iterations;
#       the warm start keeps its own 20 iterations)
#     --no-build: use build/rea_scale, rea_ik, rea_calibrate as they are (default: bring them up
#       to date first with cmake --build build --target ..., under nice)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

usage() {
  sed -n 's/^#   \(scripts\/rea-models.sh.*\)$/usage: \1/p; s/^#     //p' "$0" >&2
  exit "${1:-2}"
}

max_iterations=""
rea_cfg=config/rea_walking_subject01.yaml
build=1
variants=()
while [ $# -gt 0 ]; do
  case "$1" in
    --max-iterations)
      [ $# -ge 2 ] || { echo "rea-models: --max-iterations needs a value" >&2; usage; }
      max_iterations="$2"; shift 2 ;;
    --max-iterations=*) max_iterations="${1#*=}"; shift ;;
    --rea-config)
      [ $# -ge 2 ] || { echo "rea-models: --rea-config needs a file" >&2; usage; }
      rea_cfg="$2"; shift 2 ;;
    --rea-config=*) rea_cfg="${1#*=}"; shift ;;
    --no-build) build=0; shift ;;
    -h|--help) usage 0 ;;
    1bjm|2bjm_d|2bjm_i) variants+=("$1"); shift ;;
    *) echo "rea-models: unknown argument '$1'" >&2; usage ;;
  esac
done
if [ -n "$max_iterations" ] && ! [[ "$max_iterations" =~ ^[0-9]+$ ]]; then
  echo "rea-models: --max-iterations expects a whole number >= 0, got '$max_iterations'" >&2
  exit 2
fi
[ ${#variants[@]} -gt 0 ] || variants=(1bjm 2bjm_d 2bjm_i)

back_model() { case "$1" in 1bjm) echo 1bjm ;; 2bjm_d) echo 2bjm-d ;; 2bjm_i) echo 2bjm-i ;; esac; }
label() { case "$1" in 1bjm) echo 1BJM ;; 2bjm_d) echo 2BJM-D ;; 2bjm_i) echo 2BJM-I ;; esac; }

scale_cfg=config/scale_walking_subject01.yaml
ik_cfg=config/ik_walking_subject01.yaml
[ -f "$rea_cfg" ] || { echo "rea-models: --rea-config $rea_cfg: no such file" >&2; exit 2; }
# The committed configs name the data as ../../shared/data/... relative to config/.
shared=$(cd "$root/config/../../shared" 2>/dev/null && pwd) || {
  echo "rea-models: $root/../shared (the shared example data) not found" >&2; exit 1; }
[ -d "$shared/data/walking-subject01" ] || {
  echo "rea-models: $shared/data/walking-subject01 not found" >&2; exit 1; }

fail() {  # step variant log [status]
  echo "rea-models: step '$1' failed for variant $2${4:+ (exit status $4)}; log: ${3#"$root"/}" >&2
  if [ -s "$3" ]; then
    echo "---- last lines of ${3#"$root"/} ----" >&2
    tail -n 15 "$3" >&2
  fi
  exit 1
}

mkdir -p out/models
if [ "$build" -eq 1 ]; then
  echo "== build (rea_scale rea_ik rea_calibrate) -> out/models/build.log" >&2
  if ! nice -n 10 cmake --build build -j2 --target rea_scale rea_ik rea_calibrate >out/models/build.log 2>&1; then
    fail build "(all)" "$root/out/models/build.log"
  fi
else
  rm -f out/models/build.log
fi
for tool in rea_scale rea_ik rea_calibrate; do
  [ -x "build/$tool" ] || { echo "rea-models: build/$tool not found (build it, or drop --no-build)" >&2; exit 1; }
done

sed_escape() { printf '%s' "$1" | sed 's/[#&\\]/\\&/g'; }

# generate SRC DST VARIANT: the committed config SRC with absolute paths for VARIANT.
generate() {
  local src=$1 dst=$2 v=$3 out
  out=$(sed_escape "$root/out/models/$v")
  sed -e "s#\.\./out/scale#$out/scale#g" \
      -e "s#\.\./out/ik#$out/ik#g" \
      -e "s#\.\./out/rea/walking[A-Za-z0-9_]*#$out/rea#g" \
      -e "s#\.\./\.\./shared/#$(sed_escape "$shared")/#g" \
      -e "s#\.\./models/rea_1bjm_markers\.yaml#$(sed_escape "$root/models/rea_${v}_markers.yaml")#g" \
      -e "s#^\(  back_model:\) *[^ ]*#\1 $(back_model "$v")#" \
      "$src" >"$dst"
  # Every path left relative (outside comments) would now resolve against the wrong directory.
  if sed 's/#.*//' "$dst" | grep -n '\.\./' >&2; then
    echo "rea-models: $src has relative paths this script does not know how to rewrite (above)" >&2
    exit 1
  fi
}

for v in "${variants[@]}"; do
  out="$root/out/models/$v"
  rm -rf "$out"
  mkdir -p "$out/config" "$out/logs"
  generate "$scale_cfg" "$out/config/scale.yaml" "$v"
  generate "$ik_cfg" "$out/config/ik.yaml" "$v"
  generate "$rea_cfg" "$out/config/rea.yaml" "$v"
  grep -q "^  back_model: $(back_model "$v")\$" "$out/config/scale.yaml" || {
    echo "rea-models: could not set back_model in $out/config/scale.yaml" >&2; exit 1; }
  rea_args=(--config "$out/config/rea.yaml" --mods 1234)
  [ -z "$max_iterations" ] || rea_args+=(--max-iterations "$max_iterations")

  for step in scale ik rea; do
    case "$step" in
      scale) cmd=(build/rea_scale --config "$out/config/scale.yaml") ;;
      ik) cmd=(build/rea_ik --config "$out/config/ik.yaml") ;;
      rea) cmd=(build/rea_calibrate "${rea_args[@]}") ;;
    esac
    log="$out/logs/$step.log"
    echo "== $v ($(label "$v")): $step -> ${log#"$root"/}" >&2
    start=$SECONDS
    status=0
    nice -n 10 "${cmd[@]}" >"$log" 2>&1 || status=$?
    [ "$status" -eq 0 ] || fail "$step" "$v" "$log" "$status"
    echo "   done in $((SECONDS - start)) s" >&2
  done
  [ -f "$out/rea/summary.json" ] || fail rea "$v" "$out/logs/rea.log"
done

# The table, from the summaries of the variants run here.
summaries=()
for v in "${variants[@]}"; do summaries+=("$v=$(label "$v")=$root/out/models/$v/rea/summary.json"); done
python3 - "$root/out/models/table2.csv" "${summaries[@]}" <<'EOF'
import csv, json, sys

groups = ["pelvis", "thigh", "shank", "foot", "hindfoot", "arm", "trunk", "leg", "all"]
csv_path, runs = sys.argv[1], sys.argv[2:]
header = (["model", "dof", "dof_independent", "design_variables"] + ["rms_mm_" + g for g in groups] +
          ["hindfoot_above_best_left_mm", "hindfoot_above_best_right_mm",
           "max_mm", "residual_max_force_N", "residual_max_moment_Nm", "iterations",
           "warm_start_iterations", "wall_time_s"])
rows = []
for run in runs:
    variant, name, path = run.split("=", 2)
    with open(path) as f:
        s = json.load(f)
    rms = s["rms_mm"]
    best, got = s.get("hindfoot_best_case_rms_mm", {}), s.get("hindfoot_rms_mm", {})
    above = [got[side + "_hindfoot"] - best[side] if side in best and side + "_hindfoot" in got
             else float("nan") for side in ("left", "right")]
    rows.append([name, s["dof"], s.get("dof_independent", s["dof"]), s["design_variables"]] +
                [rms.get(g, float("nan")) for g in groups] + above +
                [s["max_mm"], s["residual_max_force_N"], s["residual_max_moment_Nm"], s["iterations"],
                 s.get("warm_start_iterations", ""), s["wall_time_s"]])
with open(csv_path, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(header)
    w.writerows(rows)

print()
print("Table 2 (walking subject01, one right gait cycle, enhanced REA, mods 1234): marker RMS per segment (mm)")
print()
print("| model | dof | design_variables | " + " | ".join(groups) +
      " | hindfoot above best case L / R | max_mm | residual_max_force_N | residual_max_moment_Nm | iterations | wall_time_s |")
print("|---|---|---|" + "---|" * len(groups) + "---|---|---|---|---|---|")
for r in rows:
    name, dof, dof_ind, dv = r[0:4]
    rms = r[4:4 + len(groups)]
    above_l, above_r, mx, fN, mNm, it, warm, wall = r[4 + len(groups):]
    dof_text = str(dof) if dof == dof_ind else "%d (%d independent)" % (dof, dof_ind)
    it_text = "%s (+%s warm start)" % (it, warm) if warm != "" else str(it)
    print("| %s | %s | %s | %s | %.2f / %.2f | %.1f | %.3g | %.3g | %s | %.1f |" % (
        name, dof_text, dv, " | ".join("%.1f" % x for x in rms), above_l, above_r, mx, fN, mNm,
        it_text, wall))
print()
print("CSV: out/models/table2.csv")
EOF
