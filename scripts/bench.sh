#!/usr/bin/env bash
# Speed of the dynamics core, measured in one run so the figures compare:
#  1. Google Benchmark: mass matrix, bias and both on the 1BJM model, double / Jet8 / Jet32;
#  2. rea against Pinocchio's C++ library (from its pip wheel) on the same URDF and state:
#     the shipped 1BJM model and example-robot-data's 36-DOF human.urdf.
# Prints medians and the rea/Pinocchio ratio. Run it on a quiet machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/install-test-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target bench_dynamics rea_dynamics >/dev/null
echo "== Google Benchmark (median of 5 repetitions), models/rea_1bjm.urdf"
build/bench_dynamics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.3 2>/dev/null | grep -E "_median" | awk '{printf "  %-26s %10s ns\n", $1, $2}'
py="$(scripts/test-python)"
human=$("$py" -c "import sys; sys.path.insert(0, 'scripts'); import crosscheck_pinocchio as c; print(c.example_robots_dir() + '/human_description/robots/human.urdf')")
echo "== rea vs Pinocchio (C++), median us per call, same URDF and state"
printf "  %-16s %5s %9s %9s %7s %9s %9s %7s %7s\n" model dof rea_M pin_M ratio rea_bias pin_bias ratio sum
for urdf in models/rea_1bjm.urdf "$human"; do
  "$py" scripts/bench_pinocchio.py --urdf "$urdf" --cpp --rea-dynamics build/rea_dynamics |
    "$py" -c "
import json, sys
r = json.load(sys.stdin)
c, d = r['cpp'], r['rea_dynamics']
dof = r.get('nv', r.get('dof', '?'))
name = sys.argv[1].split('/')[-1]
rm, pm, rb, pb = d['crba_us'], c['crba_us'], d['bias_us'], c['nonLinearEffects_us']
print('  %-16s %5s %9.2f %9.2f %7.2f %9.2f %9.2f %7.2f %7.2f' % (name, dof, rm, pm, rm / pm, rb, pb, rb / pb, (rm + rb) / (pm + pb)))
" "$urdf"
done
