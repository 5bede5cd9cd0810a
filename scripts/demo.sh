#!/usr/bin/env bash
# The main job on the built-in example, with no outside data: generates the paper's full-body
# subject (male, 1.70 m, 69 kg, 1BJM) and prints its dynamics summary; then writes a synthetic
# static and walking trial of that subject (rea_synth: 1 mm marker noise, true coordinates
# kept), calibrates a model from the static trial (rea_scale), solves inverse kinematics of the
# walking trial (rea_ik) and compares the result with the truth (rea_compare_mot). Installs
# what is missing and builds Release first. Outputs go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target rea_model rea_dynamics rea_synth rea_scale rea_ik rea_compare_mot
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
echo "Outputs in $out/ (model, marker set) and $syn/ (trials, truth, calibrated model, IK)"
