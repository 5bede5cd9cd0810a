#!/usr/bin/env bash
# Writes the paper's three full-body models and marker sets (Jackson, Hass & Fregly 2015:
# male, 1.70 m, 69 kg) into models/. Builds nothing: pass the rea_model binary as $1.
#   scripts/generate-models.sh [path/to/rea_model]   (default: build/rea_model)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build/rea_model}"
if [ ! -x "$bin" ]; then
  echo "generate-models: rea_model binary '$bin' not found or not executable (build it first)" >&2
  exit 2
fi
mkdir -p "$root/models"
subject=(--height 1.70 --mass 69 --sex male)
for back in 1bjm 2bjm-d 2bjm-i; do
  name="rea_${back//-/_}"
  "$bin" "${subject[@]}" --back "$back" --name "$name" \
    --out "$root/models/$name.urdf" --markers "$root/models/${name}_markers.yaml"
done
