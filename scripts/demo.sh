#!/usr/bin/env bash
# The main job on the built-in example, with no outside data: generates the paper's full-body
# subject (male, 1.70 m, 69 kg, 1BJM) and prints its dynamics summary; then writes a synthetic
# static and walking trial of that subject (rea_synth: 1 mm marker noise, true coordinates
# kept), calibrates a model from the static trial (rea_scale), solves inverse kinematics of the
# walking trial (rea_ik) and compares the result with the truth (rea_compare_mot). Then the REA
# itself on the synthetic subject of rea_synth --rea: a true model whose masses, inertias,
# centres of mass and lower-body joints differ from the nominal one, walking trials whose
# ground reactions are consistent with it; rea_calibrate (Mods 1-4) starts from the nominal
# model on the first trial, rea_track (Mods 1-3) runs the calibrated model on the second, and
# rea_compare_params compares the calibrated parameters with the truth. Installs what is
# missing and builds Release first. Outputs go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target rea_model rea_dynamics rea_synth rea_scale rea_ik rea_compare_mot \
  rea_calibrate rea_track rea_compare_params
out=out/demo
syn=$out/synthetic
mkdir -p "$out"
rm -rf "$syn"

echo "== model: male, 1.70 m, 69 kg, 1bjm"
build/rea_model --height 1.70 --mass 69 --sex male --back 1bjm --name subject_1bjm \
  --out "$out/subject_1bjm.urdf" --markers "$out/subject_1bjm_markers.yaml"
build/rea_dynamics --urdf "$out/subject_1bjm.urdf" --summary

echo
echo "== synthetic trials (rea_synth)"
build/rea_synth --urdf "$out/subject_1bjm.urdf" --markers "$out/subject_1bjm_markers.yaml" \
  --out "$syn" --noise-mm 1.0 --seed 1 --cycles 2

echo
echo "== static calibration (rea_scale --config config/scale_synthetic.yaml)"
build/rea_scale --config config/scale_synthetic.yaml >"$syn/rea_scale.log"
echo "segment lengths (m): measured, generating model's, ratio"
grep -E '^  (thigh|shank)_[rl] |^  hip_separation ' "$syn/rea_scale.log"
grep -E '^  RMS \(markers\)' "$syn/rea_scale.log" | awk '{printf "static marker RMS: prior offsets %s mm (averaged frame), calibrated %s mm (each frame;\n  1 mm noise per axis gives about 1.5 mm after the fit)\n", $3, $4}'
echo "report: $syn/subject_scale.txt"

echo
echo "== inverse kinematics (rea_ik --config config/ik_synthetic.yaml)"
build/rea_ik --config config/ik_synthetic.yaml >"$syn/rea_ik.log"
sed -n '/^window:/p;/^solve time:/p' "$syn/rea_ik.log"
sed -n '/^marker distance errors/,/^all/p' "$syn/rea_ik.log"
echo "report: $syn/ik/walk_ik_report.txt"

echo
echo "== coordinate recovery: rea_ik's walk_ik.mot against the truth walk_truth.mot"
build/rea_compare_mot --truth "$syn/walk_truth.mot" --estimate "$syn/ik/walk_ik.mot" \
  --urdf "$out/subject_1bjm.urdf" | tail -n +2
echo
echo "== the REA's synthetic subject (rea_synth --rea): true model, consistent ground reactions"
rea_dir=$out/rea_subject
rm -rf "$rea_dir"
build/rea_synth --urdf "$out/subject_1bjm.urdf" --markers "$out/subject_1bjm_markers.yaml" \
  --rea "$rea_dir" --noise-mm 1.0 --seed 1

summary() {  # the figures of a summary.json, one line each (its top-level keys, two spaces in)
  awk -v want="mods design_variables iterations wall_time_s residual_max_force_N residual_max_moment_Nm rms_mm hindfoot_best_case_rms_mm hindfoot_rms_mm converged stop_reason" '
    BEGIN { n = split(want, w, " "); for (i = 1; i <= n; i++) keep[w[i]] = 1 }
    /^  "[a-z_]+": / { key = $1; gsub(/[":]/, "", key); inside = ""; line = $0; sub(/^  "[a-z_]+": /, "", line)
      if (!(key in keep)) next
      if (line == "{") { inside = key; text = ""; next }
      sub(/,$/, "", line); print "  " key ": " line; next }
    inside != "" && /^    "/ { item = $0; sub(/^    /, "", item); sub(/,$/, "", item); gsub(/"/, "", item)
      text = text (text == "" ? "" : ", ") item; next }
    inside != "" && /^  }/ { print "  " inside ": " text; inside = "" }' "$1"
}

echo
echo "== rea_calibrate --config config/rea_synthetic_calibrate.yaml (Mods 1-4, from the nominal model)"
build/rea_calibrate --config config/rea_synthetic_calibrate.yaml >"$out/rea_calibrate.log" 2>&1 || {
  tail -n 20 "$out/rea_calibrate.log"; exit 1; }
grep -m1 '^design variables' "$out/rea_calibrate.log"
summary "$out/rea_calibrate/summary.json"
echo
build/rea_compare_params --truth "$rea_dir/truth_parameters.csv" \
  --calibrated "$out/rea_calibrate/walk_calib_parameters.csv"

echo
echo "== rea_track --config config/rea_synthetic_track.yaml (Mods 1-3, calibrated model, second trial)"
build/rea_track --config config/rea_synthetic_track.yaml >"$out/rea_track.log" 2>&1 || {
  tail -n 20 "$out/rea_track.log"; exit 1; }
summary "$out/rea_track/summary.json"
echo
echo "1 mm of marker noise per axis puts the noise floor of the marker distance RMS near 1.7 mm."
echo "Outputs in $out/ (model, marker set), $syn/ (trials, truth, calibrated model, IK),"
echo "$rea_dir/ (the REA's subject), $out/rea_calibrate/ and $out/rea_track/ (REA results)"
