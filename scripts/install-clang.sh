#!/usr/bin/env bash
# Installs clang and the runtimes the sanitizer and fuzzing builds need (Debian packages), when
# missing. libomp: SUNDIALS' CMake package asks for OpenMP, which clang finds only with it.
set -euo pipefail
missing=()
for p in clang libclang-rt-14-dev libomp-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-clang: installing ${missing[*]}" >&2
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
