#!/usr/bin/env bash
# Static calibration and inverse kinematics of the two example trials in ../shared/data
# (walking subject01, running subject02), with the run configs in config/. Outputs go to
# out/scale/ and out/ik/. Builds Release first if needed.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -d ../shared/data ]; then
  echo "run-shared-trials: ../shared/data not found" >&2
  exit 1
fi
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target rea_scale rea_ik >/dev/null
for subject in walking_subject01 running_subject02; do
  echo "== $subject"
  build/rea_scale --config "config/scale_${subject}.yaml" | tail -n 3
  build/rea_ik --config "config/ik_${subject}.yaml"
done
