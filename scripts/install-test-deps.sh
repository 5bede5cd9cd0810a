#!/usr/bin/env bash
# Installs the Python packages that the Pinocchio and OpenSim cross-checks and the benchmark need
# (scripts/crosscheck_pinocchio.py, scripts/crosscheck_opensim.py, scripts/bench_pinocchio.py):
# pin (Pinocchio), numpy, example-robot-data and opensim (4.6, the OpenSim API), into a
# virtual environment of the project's own (.venv-test, or REA_VENV), so a Debian Python that
# refuses pip installs (PEP 668, externally managed) works as well as any other. Creates the
# environment with PYTHON (default: python3 on PATH), installs Debian's python3-venv first if
# that Python cannot make one. Idempotent: only what is missing is installed.
# scripts/test-python prints the environment's interpreter for the scripts.
set -euo pipefail
cd "$(dirname "$0")/.."
base="${PYTHON:-python3}"
venv="${REA_VENV:-$PWD/.venv-test}"
if ! command -v "$base" >/dev/null 2>&1; then
  echo "install-test-deps: '$base' not found; install Python 3 first (apt-get install python3)" >&2
  exit 1
fi
if [ ! -x "$venv/bin/python" ]; then
  # Debian's python3 has venv without ensurepip unless python3-venv is installed.
  if ! "$base" -c "import venv, ensurepip" >/dev/null 2>&1; then
    echo "install-test-deps: installing python3-venv (Debian)" >&2
    sudo_cmd=""
    [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends python3-venv
  fi
  "$base" -m venv "$venv" || {
    echo "install-test-deps: '$base -m venv $venv' failed" >&2
    exit 1
  }
fi
py="$venv/bin/python"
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
have_module opensim || missing+=(opensim==4.6)
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-test-deps: installing ${missing[*]} into $venv" >&2
if ! "$py" -m pip install --quiet --disable-pip-version-check "${missing[@]}"; then
  echo "install-test-deps: 'pip install ${missing[*]}' into $venv failed" >&2
  exit 1
fi
have_module pinocchio && have_module numpy && have_dist example-robot-data && have_module opensim || {
  echo "install-test-deps: installed ${missing[*]} but they still cannot be imported by $py" >&2
  exit 1
}
