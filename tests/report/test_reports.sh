#!/usr/bin/env bash
# ctest: scripts/rea-report.py on a real REA run of the synthetic subject. Runs rea_synth and a
# short rea_calibrate (Mods 1-4, a few iterations, initial motion = the synthetic truth so the
# run names an initial_motion in its provenance), builds the trial page, a batch index from a
# batch.json written here (two subjects, several trials, failed and blocked steps) and a Table 3
# page; loads every page in headless Chromium (tests/report/check_pages.py: every image decoded,
# every relative link and image present, no console errors) and checks the figures on the pages
# and in summaries.csv against the summary.json files; then checks the refusals (exit 2, file
# named, nothing written). Skips (77) when the report dependencies are missing, unless CI=true.
#   tests/report/test_reports.sh REA_SYNTH REA_CALIBRATE
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
synth="$1"
calibrate="$2"
py=/usr/bin/python3
report="$root/scripts/rea-report.py"

missing=()
[ -x "$py" ] || missing+=("$py")
"$py" -c "import matplotlib" >/dev/null 2>&1 || missing+=(python3-matplotlib)
"$py" -c "import selenium" >/dev/null 2>&1 || missing+=(python3-selenium)
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
command -v chromedriver >/dev/null 2>&1 || missing+=(chromium-driver)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "${CI:-}" = "true" ]; then
    echo "test_reports: FAIL: missing ${missing[*]} (CI=true; scripts/install-report-deps.sh installs them)" >&2
    exit 1
  fi
  echo "test_reports: skipped: missing ${missing[*]} (scripts/install-report-deps.sh)" >&2
  exit 77
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/rea-report-test.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "test_reports: FAIL: $*" >&2; exit 1; }

echo "== synthetic subject and a short calibration"
"$synth" --urdf "$root/models/rea_1bjm.urdf" --markers "$root/models/rea_1bjm_markers.yaml" \
  --rea "$tmp/subject" --noise-mm 1.0 --seed 3 >"$tmp/synth.log" 2>&1 || { cat "$tmp/synth.log"; fail "rea_synth"; }
cat >"$tmp/calibrate.yaml" <<EOF
rea:
  model: $root/models/rea_1bjm.urdf
  marker_set: $tmp/subject/markers.yaml
  initial_motion: $tmp/subject/walk_calib_truth.mot
  ik_weights: {default: 1}
  mods: 1234
  integrator: {type: rk4, substeps: 2}
  solver: {max_iterations: 4}
  output: {dir: $tmp/runs/calibrate, name: walk_calib}
trial:
  markers: $tmp/subject/walk_calib.trc
  forces:
    mot: $tmp/subject/walk_calib_grf.mot
    external_loads: $tmp/subject/walk_calib_grf.xml
  window: {gait_cycle: right}
EOF
"$calibrate" --config "$tmp/calibrate.yaml" >"$tmp/calibrate.log" 2>&1 || { tail -20 "$tmp/calibrate.log"; fail "rea_calibrate"; }
run="$tmp/runs/calibrate"
[ -f "$run/walk_calib_ik_residuals.sto" ] || fail "rea_calibrate wrote no _ik_residuals.sto"

echo "== trial page"
"$py" "$report" trial "$run" >"$tmp/trial.out" 2>&1 || { cat "$tmp/trial.out"; fail "rea-report.py trial"; }
[ -f "$run/report/index.html" ] || fail "no $run/report/index.html"
for png in markers residuals angles grf parameters; do
  [ -s "$run/report/$png.png" ] || fail "no $png.png beside the trial page"
done

echo "== a joint calibration over two trials (trials:): an index and one page per trial"
{
  echo "rea:"
  echo "  model: $root/models/rea_1bjm.urdf"
  echo "  marker_set: $tmp/subject/markers.yaml"
  echo "  ik_weights: {default: 1}"
  echo "  mods: 1234"
  echo "  integrator: {type: rk4, substeps: 2}"
  echo "  solver: {max_iterations: 2}"
  echo "  output: {dir: $tmp/runs/joint, name: joint}"
  echo "trials:"
  for t in calib track; do
    echo "  - name: $t"
    echo "    initial_motion: $tmp/subject/walk_${t}_truth.mot"
    echo "    trial: {markers: $tmp/subject/walk_$t.trc, forces: {mot: $tmp/subject/walk_${t}_grf.mot," \
      "external_loads: $tmp/subject/walk_${t}_grf.xml}, window: {gait_cycle: right}}"
  done
} >"$tmp/joint.yaml"
"$calibrate" --config "$tmp/joint.yaml" >"$tmp/joint.log" 2>&1 || { tail -20 "$tmp/joint.log"; fail "rea_calibrate (joint)"; }
"$py" "$report" trial "$tmp/runs/joint" >"$tmp/joint.out" 2>&1 || { cat "$tmp/joint.out"; fail "rea-report.py trial (joint)"; }

echo "== batch: two subjects, four trials (copies of the real run, figures changed), failures"
b="$tmp/batch"
mkdir -p "$b/logs"
"$py" "$here/make_batch.py" "$run" "$b"
"$py" "$report" batch "$b" >"$tmp/batch.out" 2>&1 || { cat "$tmp/batch.out"; fail "rea-report.py batch"; }
[ -f "$b/index.html" ] && [ -f "$b/summaries.csv" ] || fail "no index.html / summaries.csv in the batch folder"

echo "== Table 3"
t3="$tmp/table3"
"$py" "$here/make_table3.py" "$run" "$t3"
"$py" "$report" table3 "$t3" >"$tmp/t3.out" 2>&1 || { cat "$tmp/t3.out"; fail "rea-report.py table3"; }
for f in table3.md table3_report.csv table3.png; do [ -s "$t3/$f" ] || fail "no $t3/$f"; done

echo "== the scale and IK steps' pages (a static and a walking trial of the synthetic subject)"
bin="$(dirname "$calibrate")"
"$synth" --urdf "$root/models/rea_1bjm.urdf" --markers "$root/models/rea_1bjm_markers.yaml" \
  --out "$tmp/syn" --noise-mm 1.0 --seed 1 >"$tmp/syn.log" 2>&1 || { cat "$tmp/syn.log"; fail "rea_synth --out"; }
sed "s#\.\./out/demo/synthetic#$tmp/syn#g" "$root/config/scale_synthetic.yaml" >"$tmp/scale.yaml"
sed "s#\.\./out/demo/synthetic#$tmp/syn#g" "$root/config/ik_synthetic.yaml" >"$tmp/ik.yaml"
"$bin/rea_scale" --config "$tmp/scale.yaml" >"$tmp/scale.log" 2>&1 || { tail "$tmp/scale.log"; fail "rea_scale"; }
"$bin/rea_ik" --config "$tmp/ik.yaml" >"$tmp/ik.log" 2>&1 || { tail "$tmp/ik.log"; fail "rea_ik"; }
scale_page=$("$py" "$report" step "$tmp/syn/subject_scale_summary.json") || fail "rea-report.py step (scale)"
ik_page=$("$py" "$report" step "$tmp/syn/ik/walk_ik_summary.json") || fail "rea-report.py step (IK)"

echo "== pages in headless Chromium, figures against summary.json"
"$py" "$here/check_pages.py" --trial "$run" --joint "$tmp/runs/joint" --batch "$b" --table3 "$t3" \
  --step "$tmp/syn/subject_scale_summary.json" "$scale_page" --step "$tmp/syn/ik/walk_ik_summary.json" "$ik_page" \
  --work "$tmp/chrome" || fail "page checks"

echo "== a trial page whose run changed is rebuilt; a batch where nothing finished says so"
one=$("$py" -c "import json,sys; b=json.load(open(sys.argv[1])); print(next(s['summary'] for s in b['steps'] if s['summary'] and s['step'] == 'track'))" "$b/batch.json")
page="$b/$(dirname "$one")/report/index.html"
[ -f "$page" ] || fail "no trial page $page after the batch report"
"$py" - "$b/$one" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["trial"] = "rebuilt_trial"
json.dump(s, open(sys.argv[1], "w"), indent=1)
PY
"$py" "$report" batch "$b" >"$tmp/batch2.out" 2>&1 || { cat "$tmp/batch2.out"; fail "rea-report.py batch (again)"; }
grep -q "rebuilt_trial" "$page" || fail "the trial page was left stale after its summary.json changed"
nb="$tmp/batch_failed"
mkdir -p "$nb/logs"
"$py" - "$b/batch.json" "$nb/batch.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
for st in b["steps"]:
    st.update(status="failed", reason="exit status 2: broken", summary=None)
json.dump(b, open(sys.argv[2], "w"), indent=1)
PY
"$py" "$report" batch "$nb" >"$tmp/batch3.out" 2>&1 || { cat "$tmp/batch3.out"; fail "rea-report.py batch (all failed)"; }
grep -q 'id=no-trials' "$nb/index.html" || fail "a batch where nothing finished draws tables"
if grep -q 'up to date' "$nb/index.html"; then fail "a batch where nothing was skipped says 'up to date'"; fi
if grep -q 'id=table2' "$nb/index.html"; then fail "a batch where nothing finished has a Table 2"; fi

echo "== refusals: exit 2, the file named, nothing written"
expect_refusal() {  # expect_refusal WHAT NEEDLE OUTDIR CMD...
  local what="$1" needle="$2" out="$3"; shift 3
  local rc=0
  "$@" >"$tmp/refusal.out" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] || { cat "$tmp/refusal.out"; fail "$what: exit $rc, expected 2"; }
  grep -qF -- "$needle" "$tmp/refusal.out" || { cat "$tmp/refusal.out"; fail "$what: message does not name $needle"; }
  if [ -n "$out" ] && [ -e "$out" ]; then fail "$what: $out was written"; fi
  if ls -a "$(dirname "${out:-$tmp/x}")" | grep -q '\.tmp-'; then fail "$what: a temporary folder was left"; fi
  echo "ok: $what: $(head -1 "$tmp/refusal.out")"
}
bad="$tmp/bad"
cp -r "$run" "$bad" && rm -rf "$bad/report"
rm "$bad/walk_calib_grf.sto"
expect_refusal "missing _grf.sto" "walk_calib_grf.sto" "$tmp/out1" "$py" "$report" trial "$bad" --out "$tmp/out1"
cp "$run/walk_calib_grf.sto" "$bad/"
sed -i '12s/\t[^\t]*$/\tnot-a-number/' "$bad/walk_calib_residuals.sto"
expect_refusal "malformed _residuals.sto" "walk_calib_residuals.sto" "$tmp/out2" "$py" "$report" trial "$bad" --out "$tmp/out2"
cp "$run/walk_calib_residuals.sto" "$bad/"
echo '{"trial": "walk_calib", "mods": ' >"$bad/summary.json"
expect_refusal "truncated summary.json" "summary.json" "$tmp/out3" "$py" "$report" trial "$bad" --out "$tmp/out3"
cp "$run/summary.json" "$bad/"
head -3 "$run/walk_calib_parameters.csv" | cut -d, -f1-5 >"$bad/walk_calib_parameters.csv"
expect_refusal "parameter table without its bounds" "walk_calib_parameters.csv" "$tmp/out4" "$py" "$report" trial "$bad" --out "$tmp/out4"
# A refused run leaves an existing report as it was.
cp -r "$run/report" "$tmp/out5"
sum_before=$(cat "$tmp/out5"/* | sha256sum)
expect_refusal "refusal keeps the old report" "walk_calib_parameters.csv" "" "$py" "$report" trial "$bad" --out "$tmp/out5"
[ "$(cat "$tmp/out5"/* | sha256sum)" = "$sum_before" ] || fail "the refused run changed the existing report"
cp "$b/batch.json" "$tmp/batch.json.good"
sed -i 's/"status": "failed"/"status": "crashed"/' "$b/batch.json"
rm -f "$b/index.html" "$b/summaries.csv"
expect_refusal "batch.json with an unknown status" "batch.json" "$b/index.html" "$py" "$report" batch "$b"
[ ! -e "$b/summaries.csv" ] || fail "summaries.csv written for a refused batch.json"
expect_refusal "no table3.csv" "table3.csv" "" "$py" "$report" table3 "$tmp/subject"
echo "test_reports: all checks passed"
