#!/usr/bin/env bash
# ctest entry for the Pinocchio cross-check: compares rea_dynamics with Pinocchio on the shipped
# models, the hand-written test URDFs and the humanoid/arm robots of example-robot-data.
# Without Pinocchio it skips (exit 77), except in CI, where that is a failure.
#   scripts/run-crosscheck.sh PATH/TO/rea_dynamics
set -euo pipefail
cd "$(dirname "$0")/.."
py="$(scripts/test-python)"
if ! "$py" -c "import pinocchio, numpy" >/dev/null 2>&1; then
  if [ "${CI:-}" = "true" ]; then
    echo "run-crosscheck: pinocchio is not importable (run scripts/install-test-deps.sh)" >&2
    exit 1
  fi
  echo "run-crosscheck: pinocchio not installed; skipped" >&2
  exit 77
fi
args=(--rea-dynamics "$1" --test-models --example-robots --lagrange)
for f in models/*.urdf; do args+=(--urdf "$f"); done
"$py" scripts/crosscheck_pinocchio.py "${args[@]}"
# Then every URDF example-robot-data ships (humanoids, arms, quadrupeds, mobile manipulators:
# up to 101 DOF, mimic joints, junk inertias on tiny links, pitch = -90 deg origins), 3 states each.
robots=$("$py" -c "import sys; sys.path.insert(0, 'scripts'); import crosscheck_pinocchio as c; print(c.example_robots_dir())")
all=(--rea-dynamics "$1" --states 3 --no-bad)
while IFS= read -r f; do all+=(--urdf "$f"); done < <(find "$robots" -name '*.urdf' | sort)
exec "$py" scripts/crosscheck_pinocchio.py "${all[@]}"
