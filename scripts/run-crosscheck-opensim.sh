#!/usr/bin/env bash
# ctest entry for the OpenSim cross-check (scripts/crosscheck_opensim.py): the shipped models
# and the test URDFs exported with rea_model --osim against rea_dynamics, then a short
# rea_calibrate on rea_synth's noise-free subject whose exported motion and loads OpenSim's
# inverse dynamics must balance at the pelvis. Without opensim it skips (exit 77), except in
# CI, where that is a failure.
#   scripts/run-crosscheck-opensim.sh BUILD_DIR   (holding rea_model, rea_dynamics, rea_synth, rea_calibrate)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="$1"
py="$(scripts/test-python)"
if ! "$py" -c "import opensim, numpy" >/dev/null 2>&1; then
  if [ "${CI:-}" = "true" ]; then
    echo "run-crosscheck-opensim: opensim is not importable (run scripts/install-test-deps.sh)" >&2
    exit 1
  fi
  echo "run-crosscheck-opensim: opensim not installed; skipped" >&2
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin/rea_synth" --urdf models/rea_1bjm.urdf --markers models/rea_1bjm_markers.yaml \
  --rea "$work/subject" --noise-mm 0 >/dev/null
# Mod 4 for one iteration: a calibrated model that differs from the one the subject was made with.
cat >"$work/run.yaml" <<YAML
rea:
  model: subject/true_model.urdf
  marker_set: subject/markers.yaml
  initial_motion: subject/walk_calib_truth.mot
  mods: 4
  solver: {max_iterations: 1, progress: false}
  output: {dir: out, name: walk}
trial:
  markers: subject/walk_calib.trc
  forces: {mot: subject/walk_calib_grf.mot, external_loads: subject/walk_calib_grf.xml}
  window: {gait_cycle: right}
YAML
"$bin/rea_calibrate" --config "$work/run.yaml" >"$work/calibrate.log" 2>&1 || {
  cat "$work/calibrate.log" >&2
  exit 1
}
args=(--bin "$bin" --rea "$work/out" --name walk)
for f in models/*.urdf; do
  m="${f%.urdf}_markers.yaml"
  if [ -f "$m" ]; then args+=(--urdf "$f=$m"); else args+=(--urdf "$f"); fi
done
for f in tests/urdf/*.urdf; do args+=(--urdf "$f"); done
exec "$py" scripts/crosscheck_opensim.py "${args[@]}"
