"""Loads the report pages in headless Chromium (chromedriver + Selenium) and checks them:
every image decoded (complete, naturalWidth > 0), every relative link and image file present,
no console errors; and the figures on the pages (data-key / data-value cells, the Table 2
cells' data-mean / data-sd) and in summaries.csv against the summary.json files.
  check_pages.py --trial RUN_DIR --batch BATCH_DIR --table3 DIR [--step SUMMARY PAGE] --work TMP"""
import argparse
import csv
import json
import math
import os
import sys
from urllib.parse import unquote, urlparse

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

SEGMENTS = ["pelvis", "thigh", "shank", "foot", "hindfoot", "arm", "trunk"]
GROUPS = SEGMENTS + ["leg", "all"]
failures = []
checks = 0


def check(cond, what):
    global checks
    checks += 1
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def close(a, b, rel=1e-9, abs_=0.0):
    return a is not None and b is not None and abs(a - b) <= max(abs_, rel * max(abs(a), abs(b)))


def browser(work):
    opts = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--allow-file-access-from-files", f"--user-data-dir={work}/profile"):
        opts.add_argument(a)
    opts.binary_location = "/usr/bin/chromium"
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)


def load(drv, path, min_images):
    """Opens a page; checks its images and relative links; returns the driver at that page."""
    path = os.path.abspath(path)
    drv.get("file://" + path)
    state = drv.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src').slice(0, 30), i.complete, i.naturalWidth])")
    check(len(state) >= min_images, f"{path}: {len(state)} images, expected at least {min_images}")
    for src, complete, width in state:
        check(complete and width > 0, f"{path}: image {src}... not decoded (complete {complete}, width {width})")
    srcs = drv.execute_script("return Array.from(document.images).map(i => i.getAttribute('src'))")
    hrefs = drv.execute_script("return Array.from(document.links).map(a => a.getAttribute('href'))")
    for ref in srcs + hrefs:
        u = urlparse(ref)
        if u.scheme in ("data", "http", "https") or ref.startswith("#"):
            continue
        target = os.path.normpath(os.path.join(os.path.dirname(path), unquote(u.path)))
        check(os.path.exists(target), f"{path}: link or image '{ref}' points at nothing ({target})")
    for entry in drv.get_log("browser"):
        check(entry.get("level") != "SEVERE", f"{path}: console: {entry.get('message')}")
    return drv


def cells(drv):
    out = {}
    for td in drv.find_elements(By.CSS_SELECTOR, "td[data-key]"):
        out.setdefault(td.get_attribute("data-key"), []).append((td.get_attribute("data-value"), td.text))
    return out


def num(v):
    return float(v) if v not in (None, "") else None


def check_trial(drv, run, summary="summary.json", page=None, motion="walk_calib_truth.mot",
                params="walk_calib_parameters.csv"):
    s = json.load(open(os.path.join(run, summary)))
    page = page or os.path.join(run, "report", "index.html")
    load(drv, page, 5)
    c = cells(drv)
    expect = {f"rms_mm.{g}": s["rms_mm"][g] for g in GROUPS}
    expect.update({f"ik_rms_mm.{g}": s["ik_rms_mm"][g] for g in GROUPS})
    for k in ("max_mm", "residual_max_force_N", "residual_max_moment_Nm", "ik_residual_rms_force_N",
              "ik_residual_rms_moment_Nm", "iterations", "wall_time_s"):
        expect[k] = s[k]
    for side, v in s["hindfoot_best_case_rms_mm"].items():
        expect[f"hindfoot_best_case_rms_mm.{side}"] = v
    for k, v in expect.items():
        check(k in c, f"trial page: no cell {k}")
        if k in c:
            shown, text = c[k][0]
            check(close(num(shown), float(v)), f"trial page: {k} = {shown}, summary.json {v}")
            try:  # the rounded figure shown agrees with the exact one
                check(close(float(text), float(v), rel=5e-3, abs_=1e-15), f"trial page: {k} shows '{text}' for {v}")
            except ValueError:
                check(False, f"trial page: {k} shows '{text}', not a number")
    # How good the result is: the solve's stop reason in words, and every warning the run printed.
    if s.get("schema_version", 1) >= 2:
        q = drv.find_element(By.ID, "quality").find_element(By.XPATH, "..").text
        check(s["solve"]["stop_reason"] in q, f"trial page: the solve's stop reason '{s['solve']['stop_reason']}' not shown")
        for w in s["warnings"]:
            check(w["message"] in q, f"trial page: warning '{w['message'][:60]}' not shown")
        check(f"Quality flags ({len(s['quality']['flags'])})" in q, "trial page: quality flag count not shown")
    # Segment RMS recomputed by the report from _rea_errors.csv: the marker grouping must give
    # summary.json's figures (5 significant digits there).
    for g in SEGMENTS:
        v = num(c.get(f"errors_rms_mm.{g}", [(None, "")])[0][0])
        check(close(v, s["rms_mm"][g], rel=1e-4), f"trial page: errors_rms_mm.{g} = {v}, summary.json {s['rms_mm'][g]}")
    v = num(c.get("sto.ik_residual_rms_force", [(None, "")])[0][0])
    check(close(v, s["ik_residual_rms_force_N"], rel=1e-3), f"IK residual RMS |F| from the .sto {v} vs summary {s['ik_residual_rms_force_N']}")
    v = num(c.get("sto.ik_residual_rms_moment", [(None, "")])[0][0])
    check(close(v, s["ik_residual_rms_moment_Nm"], rel=1e-3), f"IK residual RMS |M| from the .sto {v} vs summary {s['ik_residual_rms_moment_Nm']}")
    v = num(c.get("sto.residual_max_force", [(None, "")])[0][0])
    check(v is not None and v <= s["residual_max_force_N"] * (1 + 1e-6) + 1e-15 and v < 1e-6,
          f"REA residual max |F| at the frames {v} vs summary {s['residual_max_force_N']}")
    # Joint kinetics: the table's peaks recomputed from the .sto files the contract names.
    if s.get("schema_version", 1) >= 2 and "joint_moments_per_kg" in s.get("files", {}):
        rea = read_sto(os.path.join(run, s["files"]["joint_moments_per_kg"]))
        ik = read_sto(os.path.join(run, s["files"]["ik_joint_moments_per_kg"]))
        n_checked = 0
        for name in rea:
            key = f"jk.{name}.rea_peak"
            if key not in c:
                continue
            n_checked += 1
            check(close(num(c[key][0][0]), max(abs(v) for v in rea[name])), f"trial page: {key} vs the .sto")
            check(close(num(c[f"jk.{name}.ik_peak"][0][0]), max(abs(v) for v in ik[name])), f"trial page: IK peak of {name}")
            rms_diff = math.sqrt(sum((a - b) ** 2 for a, b in zip(rea[name], ik[name])) / len(rea[name]))
            check(close(num(c[f"jk.{name}.rms_diff"][0][0]), rms_diff), f"trial page: RMS REA - IK of {name}")
        check(n_checked == 8, f"trial page: {n_checked} joint-moment rows checked, expected 8 (4 joints x 2 sides)")
    # Every marker's RMS and max from the errors file.
    rows_e = list(csv.DictReader(open(os.path.join(run, s["files"]["marker_errors"])))) if "files" in s else []
    n_markers = 0
    for col in (rows_e[0] if rows_e else []):
        if not col.endswith("_mm") or col.startswith("frame_"):
            continue
        name = col[: -len("_mm")]
        vals = [float(r[col]) for r in rows_e if r[col] not in ("", "nan")]
        if f"marker.{name}.rms" not in c or not vals:
            continue
        n_markers += 1
        check(close(num(c[f"marker.{name}.rms"][0][0]), math.sqrt(sum(v * v for v in vals) / len(vals))),
              f"trial page: marker {name} RMS")
        check(close(num(c[f"marker.{name}.max"][0][0]), max(vals)), f"trial page: marker {name} max")
    if rows_e:
        check(n_markers == len(s.get("markers", [])),
              f"trial page: {n_markers} marker rows, summary.json has {len(s.get('markers', []))} markers")
    # The 3D view: the canvas draws something, and moving the slider moves the model's markers
    # by the amounts in _rea_markers.trc (read here independently).
    if s.get("schema_version", 1) >= 2:
        check("measured_markers" in s["files"], "summary.json names no measured_markers file")
        canvas = drv.find_element(By.ID, "view3d-canvas")
        inked = drv.execute_script("const c=arguments[0],d=c.getContext('2d').getImageData(0,0,c.width,c.height).data;"
                                   "let n=0;for(let i=3;i<d.length;i+=4)if(d[i])n++;return n;", canvas)
        check(inked > 500, f"3D view: {inked} drawn pixels, expected a drawing")
        trc = read_trc_mm(os.path.join(run, s["files"]["model_markers"]))
        slider = drv.find_element(By.ID, "view3d-slider")
        shown = {}
        for k in (0, len(trc) // 2, len(trc) - 1):
            drv.execute_script("arguments[0].value=arguments[1];arguments[0].dispatchEvent(new Event('input'));", slider, k)
            check(canvas.get_attribute("data-frame") == str(k), f"3D view: slider at {k}, canvas frame {canvas.get_attribute('data-frame')}")
            shown[k] = json.loads(canvas.get_attribute("data-model"))
            worst = max(abs(a - b / 1000.0) for p, q in zip(shown[k], trc[k]) if p for a, b in zip(p, q))
            check(worst < 2e-5, f"3D view: frame {k}'s markers differ from the .trc by {worst} m")
            # The segments' ellipsoid centres: the body's origin plus its turned centre of mass,
            # from _segments.sto and summary.json (a rotation matrix here, a quaternion product there).
            centres = json.loads(canvas.get_attribute("data-segments"))
            want = segment_centres(os.path.join(run, s["files"]["segment_frames"]), s["segments"], k)
            check(len(centres) == len(want) and len(want) >= 10, f"3D view: {len(centres)} segments drawn, expected {len(want)}")
            worst = max((abs(a - b) for p, q in zip(centres, want) for a, b in zip(p, q)), default=1.0)
            check(worst < 2e-5, f"3D view: frame {k}'s segment centres differ from _segments.sto by {worst} m")
        moved = max(abs(a - b) for p, q in zip(shown[0], shown[len(trc) // 2]) if p and q for a, b in zip(p, q))
        check(moved > 0.05, f"3D view: the markers moved {moved} m from the first frame to the middle one")
    # Gait events: inside the window, both sides in contact some time.
    t0, t1 = s["window_s"]
    ev = {k: v for k, v in c.items() if k.startswith("events.")}
    check(len(ev) == 4, f"trial page: {len(ev)} gait event cells, expected 4 (two loads)")
    n_events = 0
    for k, vals in ev.items():
        for x in vals[0][0].split():
            n_events += 1
            check(t0 <= float(x) <= t1, f"trial page: {k} at {x} s outside the window {t0}-{t1}")
    check(n_events >= 3, f"trial page: {n_events} gait events in a gait cycle, expected at least 3")
    # Calibration: the parameter groups' largest % of bound used, from the CSV.
    rows = list(csv.DictReader(open(os.path.join(run, params))))
    for g in {r["group"] for r in rows}:
        mx = max(float(r["percent_of_bound_used"]) for r in rows if r["group"] == g)
        v = num(c.get(f"params.{g}.max", [(None, "")])[0][0])
        check(close(v, mx), f"trial page: params.{g}.max = {v}, parameters.csv {mx}")
    # Links to every file of the run (all but the report itself).
    linked = {a.get_attribute("data-file") for a in drv.find_elements(By.CSS_SELECTOR, "a[data-file]")}
    if summary == "summary.json":
        files = {f for f in os.listdir(run) if os.path.isfile(os.path.join(run, f))}
    else:  # a joint set: this trial's files and the one calibrated model
        stem = summary[: -len("_summary.json")]
        name = params[: -len("_parameters.csv")]
        files = {f for f in os.listdir(run) if f.startswith(stem + "_") or f.startswith(name + "_calibrated")} | \
            {name + "_parameters.csv"}
    check(linked == files, f"trial page: links {sorted(linked)}, the run has {sorted(files)}")
    info = drv.find_element(By.ID, "summary")
    check(info.get_attribute("data-calibration") == "true", "trial page: not marked as a calibration")
    check(info.get_attribute("data-mods") == s["mods"], "trial page: mods differ from summary.json")
    text = drv.find_element(By.TAG_NAME, "body").text
    check("initial IK" in text and motion in text and
          all(other not in text for other in ("walk_calib_truth.mot", "walk_track_truth.mot") if other != motion),
          "trial page: the initial motion named in the provenance is not shown")
    print(f"trial page: {page} checked")


def segment_centres(path, shapes, k):
    """Each body with mass: origin + R(q) · centre of mass at row k of _segments.sto."""
    lines = open(path).read().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    cols = lines[end + 1].split("\t")
    row = [float(x) for x in lines[end + 2 + k].split("\t")]
    out = []
    for sh in shapes:
        if not sh.get("semi_axes_m"):
            continue
        v = {c: row[cols.index(f"{sh['link']}_{c}")] for c in ("x", "y", "z", "qw", "qx", "qy", "qz")}
        w, x, y, z = v["qw"], v["qx"], v["qy"], v["qz"]
        R = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
             [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
             [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
        c = sh["centre_m"]
        out.append([v[a] + sum(R[i][j] * c[j] for j in range(3)) for i, a in enumerate("xyz")])
    return out


def read_trc_mm(path):
    """Frames of a .trc in mm: [[(x, y, z) per marker] per frame]."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    out = []
    for line in lines[5:]:
        if line.strip():
            v = [float(x) for x in line.split("\t")[2:]]
            out.append([v[3 * m: 3 * m + 3] for m in range(len(v) // 3)])
    return out


def read_sto(path):
    """{column: [values]} of an OpenSim storage file (header up to endheader)."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.strip() == "endheader")
    cols = lines[k + 1].split("\t")
    data = [[float(x) for x in l.split("\t")] for l in lines[k + 2:] if l.strip()]
    return {c: [r[j] for r in data] for j, c in enumerate(cols)}


def check_joint(drv, run):
    joint = json.load(open(os.path.join(run, "summary.json")))
    load(drv, os.path.join(run, "report", "index.html"), 0)
    rows = drv.find_elements(By.CSS_SELECTOR, "#trials tr td a")
    check(len(rows) == len(joint["trial_summaries"]) == 2, f"joint page: {len(rows)} trial links, expected 2")
    for name, motion in zip(joint["trial_summaries"], ("walk_calib_truth.mot", "walk_track_truth.mot")):
        stem = name[: -len("_summary.json")]
        check_trial(drv, run, name, os.path.join(run, "report", stem, "index.html"), motion, "joint_parameters.csv")


def mean_sd(xs):
    m = sum(xs) / len(xs)
    return m, (math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else None)


def check_batch(drv, b, expect_trials=5, expect_tasks=("walking", "running")):
    batch = json.load(open(os.path.join(b, "batch.json")))
    done = [st for st in batch["steps"] if st["status"] in ("done", "skipped") and st["summary"]
            and st["step"] in ("calibrate", "track")]
    check(len(done) == expect_trials, f"batch.json: {len(done)} trials with a summary, expected {expect_trials}")
    sums = {st["id"]: json.load(open(os.path.join(b, st["summary"]))) for st in done}
    page = os.path.join(b, "index.html")
    load(drv, page, 1)
    tasks = sorted({st["task"] for st in done})
    # Tracked trials in #table2, calibration trials in #table2-calibration; per task the REA's
    # and the initial IK's mean ± SD.
    for table_id, kind in (("table2", "track"), ("table2-calibration", "calibrate")):
        part = [st for st in done if st["step"] == kind]
        part_tasks = [t for t in expect_tasks if any(st["task"] == t for st in part)]
        for task in part_tasks:
            for g in SEGMENTS + ["all"]:
                for attr, key in (("data-task", "rms_mm"), ("data-ik-task", "ik_rms_mm")):
                    xs = [sums[st["id"]][key][g] for st in part if st["task"] == task]
                    m, sd = mean_sd(xs)
                    what = f"batch page: {table_id} {task}/{g} {key}"
                    tds = drv.find_elements(By.CSS_SELECTOR, f'#{table_id} td[{attr}="{task}"][data-segment="{g}"]')
                    check(len(tds) == 1, f"{what}: {len(tds)} cells")
                    if not tds:
                        continue
                    td = tds[0]
                    check(close(num(td.get_attribute("data-mean")), m), f"{what}: mean {td.get_attribute('data-mean')} vs {m}")
                    check(td.get_attribute("data-n") == str(len(xs)), f"{what}: n {td.get_attribute('data-n')} vs {len(xs)}")
                    if sd is None:
                        check(td.get_attribute("data-sd") == "", f"{what}: SD of one trial shown")
                    else:
                        check(close(num(td.get_attribute("data-sd")), sd), f"{what}: SD {td.get_attribute('data-sd')} vs {sd}")
                        check(f"{m:.2f} ± {sd:.2f}" == td.text, f"{what}: shows '{td.text}'")
        heads = [th.text for th in drv.find_elements(By.CSS_SELECTOR, f"#{table_id} th")]
        want = (["segment"] + [h for t in part_tasks for h in (t, t + " IK")]) if part else []
        check(heads == want, f"batch page: {table_id} columns {heads}, expected {want}")
    check(tasks == sorted(expect_tasks), f"batch: tasks {tasks}")
    fails = [st for st in batch["steps"] if st["status"] in ("failed", "blocked")]
    rows = drv.find_elements(By.CSS_SELECTOR, "#failures tr[data-step]")
    check(len(rows) == len(fails), f"batch page: {len(rows)} failure rows, expected {len(fails)}")
    for st in fails:
        r = [x for x in rows if x.get_attribute("data-step") == st["id"]]
        check(len(r) == 1 and st["reason"] in r[0].text and st["status"] in r[0].text,
              f"batch page: failure {st['id']} not shown with its status and reason")
        if r:
            links = [a.get_attribute("href") for a in r[0].find_elements(By.TAG_NAME, "a")]
            check(any(l.endswith(st["log"]) for l in links), f"batch page: failure {st['id']} has no link to {st['log']}")
    trial_rows = drv.find_elements(By.CSS_SELECTOR, "#trials tr[data-step]")
    check(len(trial_rows) == len(done), f"batch page: {len(trial_rows)} trial rows, expected {len(done)}")
    pages = []
    for r in trial_rows:
        a = r.find_elements(By.TAG_NAME, "a")
        check(len(a) == 1, f"batch page: trial {r.get_attribute('data-step')} has no page link")
        sid = r.get_attribute("data-step")
        if sid in sums and sums[sid].get("schema_version", 1) >= 2:
            health = r.find_element(By.CSS_SELECTOR, "td[data-warnings]")
            check(health.get_attribute("data-warnings") == str(len(sums[sid]["warnings"])) and
                  health.get_attribute("data-flags") == str(len(sums[sid]["quality"]["flags"])),
                  f"batch page: trial {sid}'s warnings and flags not counted as its summary.json's")
        if a:
            pages.append(unquote(urlparse(a[0].get_attribute("href")).path))
    # summaries.csv: one row per trial, the figures of its summary.json.
    rows = list(csv.DictReader(open(os.path.join(b, "summaries.csv"))))
    check(len(rows) == len(done), f"summaries.csv: {len(rows)} rows, expected {len(done)}")
    for row in rows:
        st = next((x for x in done if x["id"] == row["id"]), None)
        check(st is not None, f"summaries.csv: unknown step {row['id']}")
        if st is None:
            continue
        s = sums[st["id"]]
        for k in ("trial", "subject", "task", "step"):
            if st[k] is None:  # a calibration's trial: the report names it from its IK step
                continue
            check(row[k] == st[k], f"summaries.csv: {st['id']} {k} '{row[k]}' vs '{st[k]}'")
        check(row["mods"] == s["mods"], f"summaries.csv: {st['id']} mods")
        for g in GROUPS:
            check(close(float(row[f"rms_mm_{g}"]), s["rms_mm"][g]), f"summaries.csv: {st['id']} rms_mm_{g}")
        for k in ("max_mm", "residual_max_force_N", "residual_max_moment_Nm", "iterations", "wall_time_s"):
            check(close(float(row[k]), float(s[k])), f"summaries.csv: {st['id']} {k} {row[k]} vs {s[k]}")
        check(close(float(row["hindfoot_best_case_right_mm"]), s["hindfoot_best_case_rms_mm"]["right"]),
              f"summaries.csv: {st['id']} hindfoot best case")
        if s.get("schema_version", 1) >= 2:
            want = " | ".join(f"{w['code']}: {w['message']}" for w in s["warnings"])
            check(row["warnings"] == want, f"summaries.csv: {st['id']} warnings '{row['warnings'][:80]}'")
            check(row["converged"] == str(s["converged"]), f"summaries.csv: {st['id']} converged")
    # The trial pages the index generated load too.
    for p in pages:
        check(os.path.isfile(p), f"batch: trial page {p} missing")
        if os.path.isfile(p):
            # markers, residuals, angles, ground reactions; a calibration adds its parameters
            run = os.path.dirname(os.path.dirname(p))
            calibration = any(f.endswith("_parameters.csv") for f in os.listdir(run))
            load(drv, p, 5 if calibration else 4)
    print(f"batch page: {page} and {len(pages)} trial pages checked")


def check_table3(drv, d):
    s = json.load(open(os.path.join(d, "mods-1234", "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "table3_report.csv"))))
    check(len(rows) == 16, f"table3_report.csv: {len(rows)} rows, expected 16")
    r = [x for x in rows if x["mods"] == "1234"]
    check(len(r) == 1 and r[0]["source"] == "mods-1234/summary.json", "table3: mods 1234 not taken from its summary.json")
    if r:
        for g in GROUPS:
            check(close(float(r[0][f"rms_mm_{g}"]), s["rms_mm"][g], rel=1e-4), f"table3: 1234 {g}")
    md = open(os.path.join(d, "table3.md")).read().splitlines()
    check(sum(1 for l in md if l.startswith("| ") and not l.startswith("| mods")) == 16, "table3.md: not 16 rows")
    drv.get("file://" + os.path.abspath(os.path.join(d, "table3.png")))
    w = drv.execute_script("return document.images.length ? document.images[0].naturalWidth : 0")
    check(w > 0, "table3.png does not decode in Chromium")
    print("table3 checked")


def check_step(drv, summary_path, page):
    """An IK or scale step's page: loads, and its figures are its summary's; the IK page's
    per-segment figures are recomputed from the errors file it names, independently."""
    s = json.load(open(summary_path))
    load(drv, page, 1 if s["step"] == "scale" else 2)
    c = cells(drv)
    if s["step"] == "ik":
        for g, v in s["rms_mm"].items():
            check(close(num(c.get("rms_mm." + g, [(None,)])[0][0]), v["rms"]), f"IK page: rms_mm.{g}")
        for m in s["markers"]:
            check(close(num(c.get("marker." + m["name"], [(None,)])[0][0]), m["rms_mm"]), f"IK page: marker {m['name']}")
        # The summary's all-marker RMS against the errors file (mm, raw markers).
        rows = list(csv.reader(open(os.path.join(os.path.dirname(summary_path), s["files"]["marker_errors"]))))
        cols = [i for i, n in enumerate(rows[0]) if n.endswith("_mm") and n[:-3] in {m["name"] for m in s["markers"]}]
        vals = [float(r[i]) for r in rows[1:] for i in cols if r[i] not in ("", "nan", "NaN")]
        check(close(math.sqrt(sum(v * v for v in vals) / len(vals)), s["rms_mm"]["all"]["rms"], rel=1e-5),
              "IK summary: all-marker RMS differs from its errors file")
        ev = drv.find_elements(By.CSS_SELECTOR, "#events-around-window tr.before")
        w0 = s["window_s"][0]
        want = {(e["foot"], e["event"]) for e in s["gait_events"] if e["time_s"] <= w0 + 1e-6}
        check(len(ev) == len(want), f"IK page: {len(ev)} events before the window, expected {len(want)}")
    else:
        for x in s["plausibility"]:
            check(close(num(c.get("length." + x["name"], [(None,)])[0][0]), x["measured_m"]), f"scale page: {x['name']}")
        for m in s["marker_residuals"]:
            shown = num(c.get("after." + m["name"], [("x",)])[0][0])
            check(shown is None if m["after_mm"] is None else close(shown, m["after_mm"]), f"scale page: {m['name']}")
        total = sum(x["mass_kg"] for x in s["segments"])
        check(close(total, s["mass_kg"], rel=1e-6), f"scale summary: segment masses sum to {total}, mass {s['mass_kg']}")
    print(f"{s['step']} page checked: {page}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trial")
    ap.add_argument("--joint")
    ap.add_argument("--batch")
    ap.add_argument("--table3")
    ap.add_argument("--step", nargs=2, action="append", default=[], metavar=("SUMMARY", "PAGE"),
                    help="an IK or scale step's summary and its page")
    ap.add_argument("--work", required=True)
    ap.add_argument("--expect-trials", type=int, default=5, help="trials with a summary in --batch")
    ap.add_argument("--expect-tasks", default="walking,running", help="its tasks, in the page's order")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    drv = browser(a.work)
    try:
        if a.trial:
            check_trial(drv, a.trial)
        if a.joint:
            check_joint(drv, a.joint)
        if a.batch:
            check_batch(drv, a.batch, a.expect_trials, tuple(a.expect_tasks.split(",")))
        if a.table3:
            check_table3(drv, a.table3)
        for summary, page in a.step:
            check_step(drv, summary, page)
    finally:
        drv.quit()
    print(f"check_pages: {checks} checks, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
