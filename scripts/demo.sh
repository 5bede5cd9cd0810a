#!/usr/bin/env bash
# The main job on the built-in example: generates the paper's full-body subject (male, 1.70 m,
# 69 kg) in all three back variants and prints each model's summary and dynamics. Installs what
# is missing and builds Release first. Outputs go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target rea_model rea_dynamics
out=out/demo
mkdir -p "$out"
for back in 1bjm 2bjm-d 2bjm-i; do
  name="subject_${back/-/_}"
  echo "== $back"
  build/rea_model --height 1.70 --mass 69 --sex male --back "$back" --name "$name" \
    --out "$out/$name.urdf" --markers "$out/${name}_markers.yaml"
  build/rea_dynamics --urdf "$out/$name.urdf" --summary
done
echo "Models and marker sets written to $out/"
