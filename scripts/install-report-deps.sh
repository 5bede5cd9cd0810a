#!/usr/bin/env bash
# Installs what scripts/rea-report.py and its test (tests/report/test_reports.sh) need, from
# Debian: matplotlib and numpy for Debian's own /usr/bin/python3 (the report script is run
# with it, not with a pyenv or venv python on PATH), Chromium, chromedriver and Selenium to
# load the generated pages headless in the test. Idempotent: checks each piece first and
# installs only what is missing (apt-get noninteractive; sudo when not root).
#   scripts/install-report-deps.sh
set -euo pipefail
py=/usr/bin/python3
missing=()
have_module() { [ -x "$py" ] && "$py" -c "import $1" >/dev/null 2>&1; }
[ -x "$py" ] || missing+=(python3)
have_module matplotlib || missing+=(python3-matplotlib)
have_module numpy || missing+=(python3-numpy)
have_module selenium || missing+=(python3-selenium)
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
command -v chromedriver >/dev/null 2>&1 || missing+=(chromium-driver)
# Fonts for the plots' labels (matplotlib ships DejaVu itself; Chromium needs a system font).
[ -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || missing+=(fonts-dejavu-core)
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
  echo "install-report-deps: missing ${missing[*]} and apt-get is not available; install them by hand" >&2
  exit 1
fi
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || {
    echo "install-report-deps: missing ${missing[*]}; not root and no sudo" >&2
    exit 1
  }
  sudo_cmd="sudo"
fi
echo "install-report-deps: installing ${missing[*]} (Debian)" >&2
export DEBIAN_FRONTEND=noninteractive
if ! $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
  # A stale package list is the usual cause; refresh it once and retry.
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
for m in matplotlib numpy selenium; do
  have_module "$m" || { echo "install-report-deps: installed, but $py still cannot import $m" >&2; exit 1; }
done
for c in chromium chromedriver; do
  command -v "$c" >/dev/null 2>&1 || { echo "install-report-deps: installed, but '$c' is not on PATH" >&2; exit 1; }
done
