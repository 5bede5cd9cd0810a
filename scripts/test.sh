#!/usr/bin/env bash
# Builds rea with warnings as errors and runs the whole test suite with ctest. Installs what is
# missing first (Debian packages, and the pip packages of the Pinocchio cross-check).
#   scripts/test.sh            (BUILD_DIR=dir to build elsewhere; default build-test)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/install-report-deps.sh || { [ "${CI:-}" != "true" ] || exit 1; echo "test.sh: warning: the report dependencies are missing; report_pages will be skipped" >&2; }
if ! scripts/install-test-deps.sh; then
  if [ "${CI:-}" = "true" ]; then
    echo "test.sh: the cross-check's Python packages could not be installed" >&2
    exit 1
  fi
  echo "test.sh: warning: Pinocchio is not available; its cross-check will be skipped" >&2
fi
build="${BUILD_DIR:-build-test}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DREA_WERROR=ON >/dev/null
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
