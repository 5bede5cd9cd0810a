#!/usr/bin/env bash
# Installs rea's build and test dependencies from Debian packages. Idempotent: only what is
# missing is installed, and nothing is fetched when everything is present.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev libceres-dev libsundials-dev
          liburdfdom-dev libtinyxml2-dev libyaml-cpp-dev libgtest-dev libbenchmark-dev
          nlohmann-json3-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
