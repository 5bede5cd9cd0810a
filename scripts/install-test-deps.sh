#!/usr/bin/env bash
# Installs the Python packages that the Pinocchio cross-check and benchmark need
# (scripts/crosscheck_pinocchio.py, scripts/bench_pinocchio.py): pin (Pinocchio), numpy and
# example-robot-data. Idempotent and quiet: a package is installed only when it is missing.
# PYTHON may name the interpreter (default: python3).
set -euo pipefail
py="${PYTHON:-python3}"
if ! command -v "$py" >/dev/null 2>&1; then
  echo "install-test-deps: '$py' not found; install Python 3 (with pip) first" >&2
  exit 1
fi
# example-robot-data ships no importable module (its URDFs live under cmeel.prefix/share), so
# it is checked for as an installed distribution instead.
have_module() { "$py" -c "import $1" >/dev/null 2>&1; }
have_dist() {
  "$py" -c "import importlib.metadata as m, sys; m.distribution(sys.argv[1])" "$1" >/dev/null 2>&1
}
missing=()
have_module pinocchio || missing+=(pin)
have_module numpy || missing+=(numpy)
have_dist example-robot-data || missing+=(example-robot-data)
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-test-deps: installing ${missing[*]}" >&2
if ! PIP_ROOT_USER_ACTION=ignore "$py" -m pip install --quiet --disable-pip-version-check \
    "${missing[@]}"; then
  echo "install-test-deps: 'pip install ${missing[*]}' failed" >&2
  exit 1
fi
have_module pinocchio && have_module numpy && have_dist example-robot-data || {
  echo "install-test-deps: installed ${missing[*]} but they still cannot be imported by $py" >&2
  exit 1
}
