#!/usr/bin/env bash
# Formats the C++ sources with the project's .clang-format (Debian's clang-format, installed
# when missing). --check: change nothing, exit 1 if a file is not formatted.
#   scripts/format.sh [--check] [FILE...]
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null 2>&1; then
  echo "format.sh: installing Debian's clang-format" >&2
  if [ "$(id -u)" -eq 0 ]; then apt-get install -y clang-format >/dev/null; else sudo apt-get install -y clang-format >/dev/null; fi
fi
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
if [ $# -eq 0 ]; then mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.hxx'); else files=("$@"); fi
if [ "$check" -eq 1 ]; then
  clang-format --style=file --dry-run --Werror "${files[@]}"
  echo "format.sh: ${#files[@]} files formatted as .clang-format says"
else
  clang-format --style=file -i "${files[@]}"
fi
