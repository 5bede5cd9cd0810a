#!/usr/bin/python3
"""Reports to look at, for the REA's outputs (run with Debian's /usr/bin/python3 + matplotlib).

  rea-report.py trial RUN_DIR [--out DIR] [--summary FILE] [--ik-motion MOT]
      PNG plots and one self-contained HTML page (default RUN_DIR/report/index.html) of one
      rea_calibrate / rea_track run: marker error per segment over the cycle, the pelvis residual
      against the one a plain inverse dynamics of the initial IK motion leaves, initial IK vs REA
      joint angles, ground reactions with the gait events, and for a calibration the parameter
      changes within their bounds.
  rea-report.py step SUMMARY [--out DIR]
      The page of an rea_ik or rea_scale step from its summary (<name>_ik_summary.json,
      <report stem>_summary.json): marker errors per segment over time and per marker, joint
      angles, stances and the gait events around the window, the residual the IK motion leaves;
      or lengths and their checks, marker residuals before and after, the motion fit.
  rea-report.py batch BATCH_DIR
      BATCH_DIR/index.html (Table 2 layout: mean +- SD of the RMS marker error per segment and
      task, a grouped bar chart of it, every failure with its reason and log, links to each
      trial's page, generated where missing) and BATCH_DIR/summaries.csv (one row per trial).
  rea-report.py table3 DIR
      From scripts/rea-table3.sh's folder: DIR/table3.md, DIR/table3_report.csv and
      DIR/table3.png (the 16 combinations of the mods per segment).

Exit status: 0 done, 2 a missing or malformed input (the message names the file and what was
expected), 1 anything else. Outputs are written whole or not at all.
"""

import argparse
import base64
import csv
import hashlib
import html
import io
import json
import math
import os
import re
import shutil
import sys
import tempfile

SEGMENTS = ["pelvis", "thigh", "shank", "foot", "hindfoot", "arm", "trunk"]
ALL_GROUPS = SEGMENTS + ["leg", "all"]
MAIN_COORDS = [
    ("pelvis_tilt", None), ("pelvis_list", None), ("pelvis_rotation", None),
    ("hip_flexion", "rl"), ("hip_adduction", "rl"), ("hip_rotation", "rl"),
    ("knee_angle", "rl"), ("ankle_angle", "rl"), ("subtalar_angle", "rl"),
]
# Contact threshold on the vertical ground reaction for the gait events (N).
CONTACT_N = 20.0


class InputError(Exception):
    """A missing or malformed input: exit status 2."""


def need(cond, path, what):
    if not cond:
        raise InputError(f"{path}: {what}")


# --------------------------------------------------------------------------- readers

def read_json(path):
    need(os.path.isfile(path), path, "missing (expected a JSON file)")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (ValueError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not valid JSON ({e})")


def read_storage(path):
    """An OpenSim .sto/.mot: header lines up to 'endheader', a tab-separated column line, rows.
    Returns (columns, rows as lists of floats, header dict)."""
    need(os.path.isfile(path), path, "missing (expected an OpenSim storage file)")
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().splitlines()
    header = {}
    end = None
    for i, line in enumerate(lines):
        if line.strip().lower() == "endheader":
            end = i
            break
        if "=" in line:
            k, v = line.split("=", 1)
            header[k.strip()] = v.strip()
    need(end is not None, path, "no 'endheader' line (expected an OpenSim .sto/.mot header)")
    body = [l for l in lines[end + 1:] if l.strip()]
    need(body, path, "no column line after 'endheader'")
    cols = body[0].split()
    need(cols and cols[0] == "time", path, f"first column is '{cols[0] if cols else ''}', expected 'time'")
    rows = []
    for n, line in enumerate(body[1:], start=end + 3):
        parts = line.split()
        need(len(parts) == len(cols), path,
             f"line {n}: {len(parts)} values, expected {len(cols)} (one per column)")
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            raise InputError(f"{path}: line {n}: a value is not a number")
    need(rows, path, "no data rows")
    return cols, rows, header


def read_csv_table(path, first_col=None, allow_empty=False):
    need(os.path.isfile(path), path, "missing (expected a CSV file)")
    with open(path, encoding="utf-8", errors="replace", newline="") as f:
        rows = list(csv.reader(f))
    rows = [r for r in rows if r]
    need(len(rows) >= (1 if allow_empty else 2), path,
         "expected a header line" + ("" if allow_empty else " and at least one row"))
    if first_col is not None:
        need(rows[0][0] == first_col, path, f"first column is '{rows[0][0]}', expected '{first_col}'")
    for n, r in enumerate(rows[1:], start=2):
        need(len(r) == len(rows[0]), path, f"line {n}: {len(r)} fields, expected {len(rows[0])}")
    return rows[0], rows[1:]


def to_float(path, line, text):
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{path}: line {line}: '{text}' is not a number")


def column(cols, rows, name):
    i = cols.index(name)
    return [r[i] for r in rows]


# --------------------------------------------------------------------------- marker groups

def marker_groups_from_yaml(path):
    """{marker: group} from a marker set YAML (markers: NAME: {body, offset, group})."""
    try:
        import yaml  # Debian's python3-yaml; optional
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
        out = {}
        for name, m in (doc or {}).get("markers", {}).items():
            if isinstance(m, dict):
                g = m.get("group") or group_of_body(str(m.get("body", "")))
                if g:
                    out[str(name)] = g
        return out
    except ImportError:
        pass
    out = {}
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = re.match(r"\s+([^:#\s]+):\s*\{(.*)\}", line)
            if not m:
                continue
            g = re.search(r"group:\s*([A-Za-z_]+)", m.group(2))
            b = re.search(r"body:\s*([A-Za-z0-9_]+)", m.group(2))
            grp = g.group(1) if g else group_of_body(b.group(1) if b else "")
            if grp:
                out[m.group(1)] = grp
    return out


def group_of_body(body):
    for prefix, g in [("pelvis", "pelvis"), ("femur", "thigh"), ("tibia", "shank"), ("talus", "foot"),
                      ("calcn", "foot"), ("toes", "foot"), ("humerus", "arm"), ("ulna", "arm"),
                      ("radius", "arm"), ("hand", "arm"), ("torso", "trunk"), ("lower_torso", "trunk")]:
        if body.startswith(prefix):
            return g
    return ""


def group_of_name(name):
    """A guess from the marker's name, used only when no marker set is at hand."""
    n = name.lower()
    # Full names (R.ASIS, L.Thigh.Upper) and Plug-in-Gait's (LASI, LTHI, LKNE, LANK, LHEE).
    rules = [("asi", "pelvis"), ("psi", "pelvis"), ("sacr", "pelvis"), ("pelvis", "pelvis"),
             ("thigh", "thigh"), ("thi", "thigh"), ("kne", "thigh"), ("shank", "shank"), ("tib", "shank"),
             ("ank", "shank"), ("heel", "foot"), ("hee", "foot"), ("toe", "foot"), ("midfoot", "foot"),
             ("foot", "foot"), ("calc", "foot"), ("mt", "foot"), ("bicep", "arm"), ("upa", "arm"),
             ("elb", "arm"), ("frm", "arm"), ("forearm", "arm"), ("wrist", "arm"), ("wr", "arm"),
             ("fin", "arm"), ("hand", "arm"), ("arm", "arm"), ("acrom", "trunk"), ("sho", "trunk"),
             ("stern", "trunk"), ("strn", "trunk"), ("clav", "trunk"), ("c7", "trunk"), ("t10", "trunk"),
             ("bak", "trunk"), ("head", "trunk"), ("hd", "trunk"), ("temple", "trunk"), ("trunk", "trunk")]
    for key, g in rules:
        if key in n:
            return g
    return ""


def segment_members(markers, groups):
    """{segment: [marker]} with hindfoot = foot markers whose name has no 'toe' (rea's roles)."""
    out = {s: [] for s in SEGMENTS}
    for m in markers:
        g = groups.get(m, "")
        if g in out:
            out[g].append(m)
        if g == "foot" and "toe" not in m.lower():
            out["hindfoot"].append(m)
    return out


# --------------------------------------------------------------------------- helpers

def rms(values):
    values = [v for v in values if v == v]
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")


def fmt(v, digits=3):
    if v is None or isinstance(v, bool):
        return "—" if v is None else str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v) or math.isinf(v):
            return "—"
        a = abs(v)
        if a != 0 and (a < 1e-3 or a >= 1e6):
            return f"{v:.{digits - 1}e}"
        return f"{v:#.{digits}g}".rstrip(".")
    return str(v)


def esc(s):
    return html.escape(str(s), quote=True)


def gait_events(times, fy):
    """Heel strikes (contact starts) and toe-offs (contact ends) from one side's vertical load."""
    strikes, offs = [], []
    for k in range(1, len(times)):
        a, b = fy[k - 1] > CONTACT_N, fy[k] > CONTACT_N
        if b and not a:
            strikes.append(times[k - 1] + (times[k] - times[k - 1]) * (CONTACT_N - fy[k - 1]) / (fy[k] - fy[k - 1]))
        elif a and not b:
            offs.append(times[k - 1] + (times[k] - times[k - 1]) * (fy[k - 1] - CONTACT_N) / (fy[k - 1] - fy[k]))
    return strikes, offs


def png_bytes(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return buf.getvalue()


def mpl():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        sys.stderr.write("rea-report: matplotlib is missing for this Python "
                         f"({sys.executable}); run scripts/install-report-deps.sh\n")
        sys.exit(1)


class Staging:
    """A folder written next to the target and renamed into place: whole or not at all."""

    def __init__(self, target):
        self.target = os.path.abspath(target)
        parent = os.path.dirname(self.target)
        os.makedirs(parent, exist_ok=True)
        self.dir = tempfile.mkdtemp(prefix="." + os.path.basename(self.target) + ".tmp-", dir=parent)

    def path(self, name):
        return os.path.join(self.dir, name)

    def commit(self):
        old = None
        if os.path.lexists(self.target):
            old = self.target + ".old-" + os.path.basename(self.dir)
            os.rename(self.target, old)
        os.chmod(self.dir, 0o755)
        os.rename(self.dir, self.target)
        if old:
            shutil.rmtree(old, ignore_errors=True) if os.path.isdir(old) else os.remove(old)

    def abort(self):
        shutil.rmtree(self.dir, ignore_errors=True)


def write_folder(out_dir, files):
    """{name: bytes} as the folder out_dir, whole or not at all (it replaces the old one)."""
    stage = Staging(out_dir)
    try:
        for name, data in files.items():
            with open(stage.path(name), "wb") as f:
                f.write(data)
        stage.commit()
    except BaseException:
        stage.abort()
        raise


def write_files_atomically(files):
    """{path: bytes}: each written to a temp file beside it, then all renamed (after all wrote)."""
    temps = []
    try:
        for path, data in files.items():
            fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp-",
                                       dir=os.path.dirname(os.path.abspath(path)))
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.chmod(tmp, 0o644)
            temps.append((tmp, path))
        for tmp, path in temps:
            os.replace(tmp, path)
    except BaseException:
        for tmp, _ in temps:
            if os.path.exists(tmp):
                os.remove(tmp)
        raise


PAGE_CSS = """
body{font-family:DejaVu Sans,Arial,sans-serif;margin:1.5em auto;max-width:1250px;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:.2em .6em;text-align:right}
th{background:#eee}td.l,th.l{text-align:left}img{max-width:100%;border:1px solid #ddd}
.note{color:#555;font-size:.92em}.fail{color:#a00}.ok{color:#070}code{background:#f3f3f3}
"""


def page(title, body, source=None):
    """An HTML page; `source`: the file it was made from, whose SHA-256 the page records (a
    batch rebuilds a trial page whose run's summary changed since)."""
    meta = f'<meta name="rea-source-sha256" content="{file_sha256(source)}">' if source else ""
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">" + meta +
            f"<title>{esc(title)}</title><style>{PAGE_CSS}</style></head>\n<body>\n"
            f"<h1>{esc(title)}</h1>\n{body}\n</body></html>\n")


def file_sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def page_is_current(page_path, source):
    """The page exists and was made from `source` as it is now (its recorded SHA-256)."""
    try:
        with open(page_path, encoding="utf-8", errors="replace") as f:
            head = f.read(4096)
    except OSError:
        return False
    m = re.search(r'<meta name="rea-source-sha256" content="([0-9a-f]{64})">', head)
    return bool(m) and os.path.isfile(source) and m.group(1) == file_sha256(source)


def img_tag(name, data, alt):
    uri = "data:image/png;base64," + base64.b64encode(data).decode("ascii")
    return f'<p><img src="{uri}" alt="{esc(alt)}" data-plot="{esc(name)}"></p>'


def cell(key, value, digits=3):
    """A table cell with the exact figure in data-value (for checks) and a rounded one shown."""
    dv = "" if value is None else repr(float(value)) if isinstance(value, (int, float)) else str(value)
    return f'<td data-key="{esc(key)}" data-value="{esc(dv)}">{esc(fmt(value, digits))}</td>'


# --------------------------------------------------------------------------- trial report

class Trial:
    """One run's files: summary, stem and what it holds."""

    def __init__(self, run_dir, summary_file=None, ik_motion=None):
        self.run_dir = os.path.abspath(run_dir)
        need(os.path.isdir(self.run_dir), run_dir, "missing (expected an rea_calibrate / rea_track output folder)")
        spath = os.path.join(self.run_dir, summary_file) if summary_file else os.path.join(self.run_dir, "summary.json")
        self.summary_path = spath
        s = read_json(spath)
        need(isinstance(s, dict), spath, "expected a JSON object")
        if "trial_summaries" in s and summary_file is None:
            names = ", ".join(str(t) for t in s.get("trial_summaries", []))
            raise InputError(f"{spath}: a joint summary of several trials ({names}); "
                             "pick one with --summary <name>_<trial>_summary.json")
        for key in ("trial", "mods", "rms_mm", "residual_max_force_N", "residual_max_moment_Nm"):
            need(key in s, spath, f"no '{key}' (expected an rea_calibrate / rea_track summary.json)")
        need(isinstance(s["rms_mm"], dict), spath, "'rms_mm' is not an object {segment: mm}")
        self.s = s
        # The files: summary.json's `files` map (the output contract, docs/outputs.md) when it
        # has one; older summaries: the stem from the summary's name or the one *_rea.mot.
        base = os.path.basename(spath)
        contract = s.get("files") if s.get("schema_version", 1) >= 2 else None
        if isinstance(contract, dict) and "motion" in contract:
            self.files = {}
            for role, name in contract.items():
                suffix = CONTRACT_SUFFIX.get(role)
                path = os.path.join(self.run_dir, str(name))
                if suffix and os.path.isfile(path):
                    self.files[suffix] = path
            self.stem = str(contract["motion"])[: -len("_rea.mot")]
        elif base.endswith("_summary.json"):
            self.stem = base[: -len("_summary.json")]
        else:
            mots = sorted(f[: -len("_rea.mot")] for f in os.listdir(self.run_dir) if f.endswith("_rea.mot"))
            need(mots, self.run_dir, "no <name>_rea.mot (expected the REA's motion beside summary.json)")
            if len(mots) > 1:
                pick = [m for m in mots if m == s["trial"] or m.endswith("_" + str(s["trial"]))]
                need(len(pick) == 1, self.run_dir, f"several <name>_rea.mot ({', '.join(mots)}); pass --summary")
                mots = pick
            self.stem = mots[0]
        if not (isinstance(contract, dict) and "motion" in contract):
            self.files = {}
            self.find_files_by_suffix()
        for suffix in ("_rea.mot", "_rea_errors.csv", "_residuals.sto", "_grf.sto"):
            need(suffix in self.files, os.path.join(self.run_dir, self.stem + suffix),
                 "missing (every rea_calibrate / rea_track run writes it)")
        self.init_rest(s, base, ik_motion)

    def find_files_by_suffix(self):
        """Summaries before the output contract (schema 1): the files by their suffixes."""
        for suffix in ("_rea.mot", "_rea_errors.csv", "_residuals.sto", "_grf.sto", "_ik_residuals.sto",
                       "_rea_markers.trc", "_report.txt", "_parameters.csv", "_calibrated.urdf",
                       "_calibrated_markers.yaml"):
            p = os.path.join(self.run_dir, self.stem + suffix)
            if os.path.isfile(p):
                self.files[suffix] = p
            elif suffix in ("_parameters.csv", "_calibrated.urdf", "_calibrated_markers.yaml"):
                # A joint set's one calibrated model: <name><suffix> where the stem is <name>_<trial>.
                shared = [f for f in os.listdir(self.run_dir) if f.endswith(suffix)
                          and self.stem.startswith(f[: -len(suffix)] + "_")]
                if len(shared) == 1:
                    self.files[suffix] = os.path.join(self.run_dir, shared[0])

    def init_rest(self, s, base, ik_motion):
        prov = s.get("provenance") or {}
        self.program = prov.get("program") if isinstance(prov, dict) else None
        self.calibration = "_parameters.csv" in self.files or self.program == "rea_calibrate"
        if self.calibration:
            need("_parameters.csv" in self.files, os.path.join(self.run_dir, self.stem + "_parameters.csv"),
                 "missing (a calibration run writes its parameter table)")
        self.prov_files = {}
        for f in (prov.get("files") or []) if isinstance(prov, dict) else []:
            if isinstance(f, dict) and "role" in f and "path" in f:
                self.prov_files[f["role"]] = f["path"]
        self.ik_motion = None
        self.ik_motion_note = ""
        cand = ik_motion
        # In a joint set, trial k's initial motion is role trials[k].initial_motion (k from the
        # joint summary's list), else the config's own initial_motion.
        k = None
        joint_path = os.path.join(self.run_dir, "summary.json")
        if base.endswith("_summary.json") and os.path.isfile(joint_path):
            try:
                names = json.load(open(joint_path, encoding="utf-8")).get("trial_summaries") or []
                k = [str(n) for n in names].index(base)
            except (ValueError, AttributeError):
                k = None
        if cand is None:
            cand = self.prov_files.get(f"trials[{k}].initial_motion") if k is not None else None
        if cand is None:
            cand = self.prov_files.get("initial_motion")
        if cand is not None:
            resolved = self.resolve(cand)
            if resolved:
                self.ik_motion = resolved
            elif ik_motion is not None:
                raise InputError(f"{ik_motion}: missing (expected the initial IK motion .mot)")
            else:
                self.ik_motion_note = f"the initial motion named in summary.json ({cand}) is not found"
        else:
            self.ik_motion_note = ("summary.json names no initial motion (the run solved its own IK "
                                   "and keeps no motion file of it), so the REA's angles are shown alone")

    def resolve(self, p):
        """A provenance path: as given (relative to the working directory the run had, usually
        the project root), or relative to the run folder, or to the folders above it."""
        if os.path.isabs(p):
            return p if os.path.isfile(p) else None
        tries = [os.path.abspath(p), os.path.join(self.run_dir, p)]
        d = self.run_dir
        for _ in range(6):
            d = os.path.dirname(d)
            tries.append(os.path.join(d, p))
        for t in tries:
            if os.path.isfile(t):
                return t
        return None

    def marker_groups(self, markers):
        # summary.json's own marker list (segment of every marker: the run's, schema 2).
        listed = {m.get("name"): m.get("segment") for m in self.s.get("markers", []) if isinstance(m, dict)}
        if listed and any(m in listed for m in markers):
            return {m: listed.get(m) or group_of_name(m) for m in markers}, "summary.json (the run's own marker roles)"
        for src in (self.files.get("_calibrated_markers.yaml"),
                    self.resolve(self.prov_files["marker_set"]) if "marker_set" in self.prov_files else None):
            if src and os.path.isfile(src):
                g = marker_groups_from_yaml(src)
                if any(m in g for m in markers):
                    return {m: g.get(m, group_of_name(m)) for m in markers}, os.path.basename(src)
        return {m: group_of_name(m) for m in markers}, "marker names (no marker set found)"


def load_trial_data(t):
    d = {}
    cols, rows, hdr = read_storage(t.files["_rea.mot"])
    d["mot"] = (cols, rows, hdr)
    d["time"] = column(cols, rows, "time")
    ecols, erows = read_csv_table(t.files["_rea_errors.csv"], "time")
    path = t.files["_rea_errors.csv"]
    etab = [[to_float(path, n + 2, v) for v in r] for n, r in enumerate(erows)]
    markers = [c[:-3] if c.endswith("_mm") else c for c in ecols[1:]]
    d["errors"] = (markers, [r[0] for r in etab], [r[1:] for r in etab])
    d["ik_errors"] = None
    if "_ik_errors.csv" in t.files:
        icols, irows = read_csv_table(t.files["_ik_errors.csv"], "time")
        ipath = t.files["_ik_errors.csv"]
        itab = [[to_float(ipath, n + 2, v) for v in r] for n, r in enumerate(irows)]
        d["ik_errors"] = ([c[:-3] if c.endswith("_mm") else c for c in icols[1:]], [r[0] for r in itab], [r[1:] for r in itab])
    d["res"] = read_storage(t.files["_residuals.sto"])
    d["grf"] = read_storage(t.files["_grf.sto"])
    for name, (c, _, _) in (("_residuals.sto", d["res"]),):
        need(len(c) >= 7, t.files[name], "expected time and 6 residual columns (force x y z, moment x y z)")
    d["ik_res"] = read_storage(t.files["_ik_residuals.sto"]) if "_ik_residuals.sto" in t.files else None
    if d["ik_res"]:
        need(len(d["ik_res"][0]) >= 7, t.files["_ik_residuals.sto"], "expected time and 6 residual columns")
    gc = d["grf"][0]
    d["loads"] = [c[: -len("_force_vy")] for c in gc if c.endswith("_force_vy")]
    need(d["loads"], t.files["_grf.sto"], "no '<load>_force_vy' column (expected the vertical load, y up)")
    # "ExternalForce_1 on calcn_r" in load_registration names the body a load acts on.
    bodies = {}
    for tr in ((t.s.get("load_registration") or {}).get("tracks") or []):
        m = re.match(r"(\S+) on (\S+)", str(tr.get("load", "")) if isinstance(tr, dict) else "")
        if m:
            bodies[m.group(1)] = m.group(2)
    d["load_label"] = {l: (f"{l} ({bodies[l]})" if l in bodies else l) for l in d["loads"]}
    if t.ik_motion:
        d["ik_mot"] = read_storage(t.ik_motion)
    # Joint kinetics (summary.json schema 2 runs write them): per kg, REA and IK.
    for key, suffix in (("jm", "_joint_moments_per_kg.sto"), ("ik_jm", "_ik_joint_moments_per_kg.sto"),
                        ("jp", "_joint_powers.sto"), ("ik_jp", "_ik_joint_powers.sto")):
        d[key] = read_storage(t.files[suffix]) if suffix in t.files else None
    if t.calibration:
        pcols, prows = read_csv_table(t.files["_parameters.csv"], "variable", allow_empty=True)
        path = t.files["_parameters.csv"]
        for k in ("group", "initial", "calibrated", "lower", "upper", "percent_of_bound_used"):
            need(k in pcols, path, f"no '{k}' column")
        ix = {k: pcols.index(k) for k in pcols}
        params = []
        for n, r in enumerate(prows, start=2):
            params.append({"variable": r[0], "group": r[ix["group"]],
                           **{k: to_float(path, n, r[ix[k]]) for k in
                              ("initial", "calibrated", "lower", "upper", "percent_of_bound_used")}})
        d["params"] = params
    return d


def plot_markers(plt, t, d, events):
    markers, times, vals = d["errors"]
    ik = d.get("ik_errors")
    groups, source = t.marker_groups(markers)
    members = segment_members(markers, groups)
    fig, ax = plt.subplots(figsize=(11, 4.8))
    stats = {}
    colors = plt.get_cmap("tab10")
    for k, seg in enumerate(SEGMENTS):
        idx = [markers.index(m) for m in members[seg]]
        if not idx:
            continue
        per_frame = [rms([row[i] for i in idx]) for row in vals]
        stats[seg] = rms([row[i] for row in vals for i in idx])
        ax.plot(times, per_frame, color=colors(k), lw=1.6 if seg != "hindfoot" else 2.2,
                label=f"{seg} (RMS {stats[seg]:.2f} mm)")
        if ik and all(m in ik[0] for m in members[seg]):
            jdx = [ik[0].index(m) for m in members[seg]]
            ax.plot(ik[1], [rms([row[j] for j in jdx]) for row in ik[2]], color=colors(k), lw=0.9, ls="--",
                    label=f"{seg}, initial IK (RMS {rms([row[j] for row in ik[2] for j in jdx]):.2f} mm)")
    add_events(ax, events)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("marker distance error, RMS over the segment's markers (mm)")
    ax.set_title(f"{trial_title(t.s)}: marker error per segment, REA (solid, mods {t.s['mods']})"
                 + (" and the initial IK it started from (dashed)" if ik else ""), fontsize=9)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, title="segment")
    fig.tight_layout()
    return png_bytes(fig), stats, members, source


LOAD_COLORS = ["tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown"]


def add_events(ax, events, label=True):
    """Vertical lines at the heel strikes (solid) and toe-offs (dotted), one colour per load."""
    first = set()
    for k, (side, (hs, to)) in enumerate(events.items()):
        color = LOAD_COLORS[k % len(LOAD_COLORS)]
        for kind, xs, ls in (("heel strike", hs, "-"), ("toe-off", to, ":")):
            for x in xs:
                key = f"{side} {kind}"
                ax.axvline(x, color=color, ls=ls, lw=0.9, alpha=0.6,
                           label=key if label and key not in first else None)
                first.add(key)


def plot_residuals(plt, t, d, events):
    cols, rows, _ = d["res"]
    time = column(cols, rows, "time")
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    comp = ["x", "y", "z"]
    colors = ["tab:red", "tab:green", "tab:blue"]
    for a, (ax, unit, what, off) in enumerate(((axes[0], "N", "force", 1), (axes[1], "N·m", "moment", 4))):
        if d["ik_res"]:
            ic, ir, _ = d["ik_res"]
            it = column(ic, ir, "time")
            for j in range(3):
                ax.plot(it, [r[off + j] for r in ir], color=colors[j], lw=1.2, ls="--",
                        label=f"inverse dynamics of the IK motion, {what} {comp[j]}")
        rea_max = max(math.sqrt(sum(r[off + j] ** 2 for j in range(3))) for r in rows)
        for j in range(3):
            ax.plot(time, [r[off + j] for r in rows], color=colors[j], lw=2.2, label=f"REA, {what} {comp[j]}")
        key = "residual_max_force_N" if off == 1 else "residual_max_moment_Nm"
        text = f"REA: max |{what[0].upper()}| {rea_max:.2g} {unit} at the frames"
        if isinstance(t.s.get(key), (int, float)):
            text += f", {t.s[key]:.2g} {unit} at every integrator stage (summary.json)"
        if d["ik_res"]:
            ik_rms = math.sqrt(sum(sum(r[off + j] ** 2 for j in range(3)) for r in ir) / len(ir))
            text += f"\nIK motion's inverse dynamics: RMS |{what[0].upper()}| {ik_rms:.3g} {unit}"
        ax.text(0.01, 0.97, text, transform=ax.transAxes, va="top", fontsize=8,
                bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))
        add_events(ax, events, label=False)
        ax.axhline(0, color="black", lw=0.6)
        # OpenSim's guideline for RRA: peak residual forces below 10-20 N, moments below 75 N m.
        for level in (RRA_PEAK_FORCE_N if off == 1 else RRA_PEAK_MOMENT_NM):
            for sign in (1, -1):
                ax.axhline(sign * level, color="0.4", lw=0.8, ls=":")
        ax.plot([], [], color="0.4", lw=0.8, ls=":",
                label="OpenSim's RRA guideline, peak " + ("10-20 N" if off == 1 else "75 N·m"))
        series = [[r[off + j] for r in ir] for j in range(3)] if d["ik_res"] else []
        lim = central_limits(series + [[r[off + j] for r in rows] for j in range(3)])
        top = max(abs(lim[0]), abs(lim[1]), (RRA_PEAK_FORCE_N if off == 1 else RRA_PEAK_MOMENT_NM)[-1] * 1.1) if lim else None
        if top:
            ax.set_ylim(-top, top)
        weight = body_weight_N(t.s)
        if weight:
            # The same axis in % of body weight (forces) or of body weight x height (moments).
            height = t.s.get("height_m") if isinstance(t.s.get("height_m"), (int, float)) else None
            ref = weight if off == 1 else (weight * height if height else None)
            if ref:
                sec = ax.secondary_yaxis("right", functions=(lambda v, r=ref: 100 * v / r, lambda v, r=ref: v * r / 100))
                sec.set_ylabel("% of body weight" if off == 1 else "% of body weight × height", fontsize=8)
        ax.set_ylabel(f"pelvis residual {what} ({unit})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.08, 1.0))
    axes[1].set_xlabel("time (s)")
    axes[0].set_title((f"{trial_title(t.s)}: pelvis residual load — REA (solid, zero) vs plain inverse dynamics "
                       "of the initial IK motion (dashed)" if d["ik_res"] else
                       f"{trial_title(t.s)}: pelvis residual load of the REA (no _ik_residuals.sto in this run)")
                      + "\nforces along the lab's axes (y up), moments about the whole-body centre of mass; "
                        "axes from the window's central 90 %", fontsize=8)
    fig.tight_layout()
    return png_bytes(fig)


RRA_PEAK_FORCE_N = (10.0, 20.0)
RRA_PEAK_MOMENT_NM = (75.0,)


def body_weight_N(s):
    m = joint_kinetics_mass(s)
    return 9.81 * m if m else None


KINETIC_JOINTS = [("hip_flexion", "hip flexion"), ("hip_adduction", "hip adduction"), ("knee_angle", "knee"),
                  ("ankle_angle", "ankle")]


def central_limits(series, share=0.05, margin=1.3):
    """y-limits from the central part of each series (the first and last `share` of the frames
    left out): the accelerations at a window's ends, where the curves are least constrained,
    would otherwise set the axes."""
    vals = []
    for ys in series:
        n = len(ys)
        k = int(share * n)
        vals += [v for v in ys[k: n - k] if v == v]
    if not vals:
        return None
    lo, hi = min(vals), max(vals)
    mid, half = (lo + hi) / 2, max((hi - lo) / 2, 1e-9) * margin
    return mid - half, mid + half


def joint_series(store, name, scale=1.0):
    if not store:
        return None, None
    cols, rows, _ = store
    if name not in cols:
        return None, None
    return column(cols, rows, "time"), [v * scale for v in column(cols, rows, name)]


def joint_kinetics_mass(s):
    jk = s.get("joint_kinetics") or {}
    m = jk.get("mass_kg") if isinstance(jk, dict) else None
    return m if isinstance(m, (int, float)) and m > 0 else None


def plot_joint_kinetics(plt, t, d, events):
    """Net joint moments and powers per kg: the REA's motion (solid) against plain inverse
    dynamics of the initial IK motion (dashed), both sides."""
    mass = joint_kinetics_mass(t.s)
    fig, axes = plt.subplots(len(KINETIC_JOINTS), 2, figsize=(12, 2.4 * len(KINETIC_JOINTS)), sharex=True)
    side_color = {"r": "tab:blue", "l": "tab:orange"}
    for row, (coord, label) in enumerate(KINETIC_JOINTS):
        for col, (rea_key, ik_key, suffix, unit, scale) in enumerate(
                (("jm", "ik_jm", "_moment", "N·m/kg", 1.0), ("jp", "ik_jp", "_power", "W/kg", 1.0 / mass if mass else None))):
            ax = axes[row][col]
            shown = []
            if scale is None:
                ax.text(0.5, 0.5, "no mass in summary.json", transform=ax.transAxes, ha="center")
                continue
            for side in ("r", "l"):
                name = f"{coord}_{side}{suffix}"
                for key, ls, lw, who in ((rea_key, "-", 1.8, "REA"), (ik_key, "--", 1.0, "IK, inverse dynamics")):
                    x, y = joint_series(d.get(key), name, scale)
                    if x is None:
                        continue
                    ax.plot(x, y, ls=ls, lw=lw, color=side_color[side], label=f"{who}, {side}")
                    shown.append(y)
            lim = central_limits(shown)
            if lim:
                ax.set_ylim(*lim)
            add_events(ax, events, label=False)
            ax.axhline(0, color="black", lw=0.5)
            ax.set_ylabel(f"{label} ({unit})", fontsize=8)
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title("net joint moment" if col == 0 else "joint power", fontsize=10)
                ax.legend(fontsize=7, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{trial_title(t.s)}: joint kinetics per kg — REA (solid) vs plain inverse dynamics of the "
                 "initial IK motion (dashed); axes from the window's central 90 %", fontsize=10)
    fig.tight_layout()
    return png_bytes(fig)


def joint_kinetics_table(t, d):
    """Per joint and side: the peak |moment| per kg of the REA and of the IK's inverse dynamics,
    and their RMS difference over the window."""
    if not d.get("jm"):
        return "<p class=note>This run has no joint moments (made by an older rea).</p>"
    rows = ["<table id=joint-kinetics><tr><th class=l>coordinate</th><th>REA peak |moment| (N·m/kg)</th>"
            "<th>IK peak |moment| (N·m/kg)</th><th>RMS REA − IK (N·m/kg)</th><th>REA peak |power| (W/kg)</th></tr>"]
    mass = joint_kinetics_mass(t.s)
    for coord, _ in KINETIC_JOINTS:
        for side in ("r", "l"):
            name = f"{coord}_{side}_moment"
            _, rea = joint_series(d["jm"], name)
            if rea is None:
                continue
            _, ik = joint_series(d.get("ik_jm"), name)
            _, pw = joint_series(d.get("jp"), f"{coord}_{side}_power", 1.0 / mass if mass else 1.0)
            diff = (math.sqrt(sum((a - b) ** 2 for a, b in zip(rea, ik)) / len(rea)) if ik and len(ik) == len(rea) else None)
            rows.append(f"<tr><td class=l>{coord}_{side}</td>{cell('jk.' + name + '.rea_peak', max(abs(v) for v in rea))}"
                        f"{cell('jk.' + name + '.ik_peak', max(abs(v) for v in ik) if ik else None)}"
                        f"{cell('jk.' + name + '.rms_diff', diff)}"
                        f"{cell('jk.' + coord + '_' + side + '_power.rea_peak', max(abs(v) for v in pw) if pw and mass else None)}</tr>")
    return "\n".join(rows) + "</table>"


def marker_table(t, d):
    """Every marker: its segment, role and weight (summary.json `markers`) and its RMS and
    largest distance error over the window (the errors file)."""
    names, _, tab = d["errors"]
    info = {m.get("name"): m for m in (t.s.get("markers") or []) if isinstance(m, dict)}
    rows = ["<details><summary>every marker</summary><table id=markers><tr><th class=l>marker</th><th class=l>segment</th>"
            "<th class=l>role</th><th>weight</th><th>RMS (mm)</th><th>max (mm)</th></tr>"]
    for j, name in enumerate(names):
        if name in ("frame_rms", "frame_max", "frame"):
            continue
        vals = [r[j] for r in tab if r[j] == r[j]]
        if not vals:
            continue
        m = info.get(name, {})
        rows.append(f'<tr data-marker="{esc(name)}"><td class=l>{esc(name)}</td><td class=l>{esc(m.get("segment", ""))}</td>'
                    f'<td class=l>{esc(m.get("role", ""))}</td><td>{esc(m.get("weight", ""))}</td>'
                    f"{cell('marker.' + name + '.rms', rms(vals))}{cell('marker.' + name + '.max', max(vals))}</tr>")
    return "\n".join(rows) + "</table></details>"


def read_trc(path):
    """(names, times, frames) of a .trc: frames[f][m] = (x, y, z) in metres (None: no sample)."""
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().splitlines()
    need(len(lines) > 5, path, "expected a .trc (5 header lines and data)")
    meta = dict(zip(lines[1].split("\t"), lines[2].split("\t")))
    scale = 0.001 if meta.get("Units", "mm").strip().lower() == "mm" else 1.0
    names = [n for n in lines[3].split("\t")[2:] if n.strip()]
    times, frames = [], []
    for n, line in enumerate(lines[5:], start=6):
        if not line.strip():
            continue
        cells = line.split("\t")
        times.append(to_float(path, n, cells[1]))
        pts = []
        for m in range(len(names)):
            xyz = cells[2 + 3 * m: 5 + 3 * m]
            try:
                v = [float(x) * scale for x in xyz]
                pts.append(v if len(v) == 3 and all(x == x for x in v) else None)
            except ValueError:
                pts.append(None)
        frames.append(pts)
    return names, times, frames


def view3d(t, d, events):
    """The trial in 3D, offline: the model's segments on the REA's motion (each body's display
    ellipsoid at its centre of mass, lines joining the joint centres), its markers joined per body, the
    measured markers beside them, the ground reactions as arrows at their centres of pressure
    (estimated ones dashed), a time slider, play / pause and the gait events. A plain <canvas>
    and forty lines of JavaScript in the page: no library to vendor or keep up to date, and the
    page stays one self-contained file (orthographic view, drag to turn it)."""
    if "_rea_markers.trc" not in t.files or "_measured_markers.trc" not in t.files:
        return "<p class=note>This run has no <code>_measured_markers.trc</code> (made by an older rea): no 3D view.</p>"
    names, times, model = read_trc(t.files["_rea_markers.trc"])
    mnames, mtimes, measured = read_trc(t.files["_measured_markers.trc"])
    need(len(mtimes) == len(times), t.files["_measured_markers.trc"], f"{len(mtimes)} frames, the model's markers {len(times)}")
    body = {m.get("name"): m.get("body") for m in (t.s.get("markers") or []) if isinstance(m, dict)}
    bodies = {}
    for k, n in enumerate(names):
        bodies.setdefault(body.get(n, "?"), []).append(k)
    cols, rows, _ = d["grf"]
    loads = []
    for l in d["loads"]:
        ix = [cols.index(f"{l}_{c}") if f"{l}_{c}" in cols else None for c in
              ("force_vx", "force_vy", "force_vz", "point_px", "point_py", "point_pz")]
        if None in ix:
            continue
        loads.append({"name": d["load_label"].get(l, l), "estimated": l.startswith("estimated"),
                      "f": [[round(r[i], 2) for i in ix[:3]] for r in rows], "p": [[round(r[i], 4) for i in ix[3:]] for r in rows]})
    mix = [mnames.index(n) if n in mnames else -1 for n in names]
    seg = segments3d(t, len(times))
    data = {"times": [round(x, 5) for x in times], "names": names,
            "model": [[None if p is None else [round(c, 5) for c in p] for p in fr] for fr in model],
            "measured": [[None if k < 0 or fr[k] is None else [round(c, 5) for c in fr[k]] for k in mix] for fr in measured],
            "bodies": list(bodies.values()), "loads": loads, "seg": seg,
            "events": sorted(round(x, 4) for hs, to in events.values() for x in hs + to)}
    blob = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return VIEW3D_HTML.replace("@DATA@", blob)


def segments3d(t, frames):
    """The model's bodies for the 3D view: each body's origin and orientation per frame (from
    _segments.sto) and its fixed shape (summary.json `segments`); None for an older run."""
    shapes = t.s.get("segments")
    if "_segments.sto" not in t.files or not isinstance(shapes, list):
        return None
    path = t.files["_segments.sto"]
    cols, rows, _ = read_storage(path)
    need(len(rows) == frames, path, f"{len(rows)} rows, the model's markers {frames} frames")
    ix = []
    for sh in shapes:
        link = str(sh.get("link"))
        need(all(f"{link}_{c}" in cols for c in ("x", "y", "z", "qw", "qx", "qy", "qz")), path,
             f"no columns for body '{link}' of summary.json's segments")
        ix.append([cols.index(f"{link}_{c}") for c in ("x", "y", "z", "qw", "qx", "qy", "qz")])
    def massive_ancestor(i):  # a bone joins a body with mass to the nearest one above it
        p = shapes[i].get("parent", -1)
        while isinstance(p, int) and 0 <= p < len(shapes) and not shapes[p].get("semi_axes_m"):
            p = shapes[p].get("parent", -1)
        return p if isinstance(p, int) and 0 <= p < len(shapes) and shapes[i].get("semi_axes_m") else -1

    return {"shapes": [{"parent": massive_ancestor(i), "c": sh.get("centre_m"), "A": sh.get("semi_axes_m")}
                       for i, sh in enumerate(shapes)],
            "frames": [[[round(r[i], 5) for i in b] for b in ix] for r in rows]}


VIEW3D_HTML = """<div id=view3d><canvas id=view3d-canvas width=900 height=520 style="border:1px solid #ccc;cursor:grab"></canvas>
<p><button id=view3d-play type=button>play</button> <input id=view3d-slider type=range min=0 value=0 style="width:600px">
<span id=view3d-time></span></p><p class=note>The model's segments on the REA's motion (grey: each body's solid
ellipsoid of its mass and inertia at its centre of mass, and lines joining the joint centres), its markers (blue,
joined per body), the measured markers (red), the ground reactions at their centres of pressure (green arrows, 1 mm per 1.5 N; estimated
loads dashed), the floor's 0.5 m grid; the time says when a frame is a gait event. Drag to turn the view.</p></div>
<script id=view3d-data type="application/json">@DATA@</script>
<script>(function(){
const D=JSON.parse(document.getElementById('view3d-data').textContent),cv=document.getElementById('view3d-canvas'),
g=cv.getContext('2d'),sl=document.getElementById('view3d-slider'),tl=document.getElementById('view3d-time'),
pb=document.getElementById('view3d-play');let az=0.6,el=0.25,frame=0,timer=null,drag=null;
sl.max=D.times.length-1;const all=[].concat(...D.model.map(f=>f.filter(p=>p)));
const lo=[0,1,2].map(i=>Math.min(...all.map(p=>p[i]))),hi=[0,1,2].map(i=>Math.max(...all.map(p=>p[i])));
lo[1]=Math.min(lo[1],0);const c=[0,1,2].map(i=>(lo[i]+hi[i])/2);
const k=0.8*Math.min(cv.width/Math.max(hi[0]-lo[0],hi[2]-lo[2],1),cv.height/Math.max(hi[1]-lo[1],1));
function floor(){g.strokeStyle='#ddd';g.lineWidth=1;for(let x=Math.floor(lo[0]*2)/2;x<=hi[0]+0.5;x+=0.5){
const a=pr([x,0,lo[2]-0.5]),b=pr([x,0,hi[2]+0.5]);g.beginPath();g.moveTo(a[0],a[1]);g.lineTo(b[0],b[1]);g.stroke();}
for(let z=Math.floor(lo[2]*2)/2-0.5;z<=hi[2]+0.5;z+=0.5){const a=pr([lo[0]-0.5,0,z]),b=pr([hi[0]+0.5,0,z]);
g.beginPath();g.moveTo(a[0],a[1]);g.lineTo(b[0],b[1]);g.stroke();}}
function pr(p){const x=p[0]-c[0],y=p[1]-c[1],z=p[2]-c[2],ca=Math.cos(az),sa=Math.sin(az),ce=Math.cos(el),se=Math.sin(el);
const u=ca*x-sa*z,w=sa*x+ca*z,v=ce*y-se*w;return[cv.width/2+k*u,cv.height/2-k*v];}
function dot(p,col,r){const q=pr(p);g.fillStyle=col;g.beginPath();g.arc(q[0],q[1],r,0,7);g.fill();}
function rot(q,v){const w=q[3],x=q[4],y=q[5],z=q[6],tx=2*(y*v[2]-z*v[1]),ty=2*(z*v[0]-x*v[2]),tz=2*(x*v[1]-y*v[0]);
return[v[0]+w*tx+y*tz-z*ty,v[1]+w*ty+z*tx-x*tz,v[2]+w*tz+x*ty-y*tx];}
function add(a,b){return[a[0]+b[0],a[1]+b[1],a[2]+b[2]];}
function segs(f){if(!D.seg)return[];const F=D.seg.frames[f],out=[];g.strokeStyle='#999';g.lineWidth=2.5;
D.seg.shapes.forEach((s,i)=>{const P=F[i];if(s.parent>=0){const Q=F[s.parent];
if(Math.hypot(P[0]-Q[0],P[1]-Q[1],P[2]-Q[2])>0.005){const a=pr(Q),b=pr(P);g.beginPath();g.moveTo(a[0],a[1]);g.lineTo(b[0],b[1]);g.stroke();}}});
g.lineWidth=1;g.strokeStyle='rgba(120,120,120,0.55)';
D.seg.shapes.forEach((s,i)=>{if(!s.A)return;const P=F[i],C=add(P,rot(P,s.c)),A=s.A.map(a=>rot(P,a));out.push(C);
for(const[j,k]of[[0,1],[1,2],[0,2]]){g.beginPath();for(let n=0;n<=24;n++){const t=n*Math.PI/12,
q=pr(add(C,add(A[j].map(x=>x*Math.cos(t)),A[k].map(x=>x*Math.sin(t)))));n?g.lineTo(q[0],q[1]):g.moveTo(q[0],q[1]);}g.stroke();}});
return out;}
function draw(){const f=frame;g.clearRect(0,0,cv.width,cv.height);floor();const centres=segs(f);g.lineWidth=1.5;g.strokeStyle='#7aa6d6';
for(const b of D.bodies){const pts=b.map(i=>D.model[f][i]).filter(p=>p);if(pts.length<2)continue;g.beginPath();
pts.concat([pts[0]]).forEach((p,j)=>{const q=pr(p);j?g.lineTo(q[0],q[1]):g.moveTo(q[0],q[1]);});g.stroke();}
D.measured[f].forEach(p=>p&&dot(p,'#d62728',2.5));D.model[f].forEach(p=>p&&dot(p,'#1f5fa8',3));
for(const l of D.loads){const F=l.f[f],P=l.p[f];if(Math.hypot(...F)<20)continue;const a=pr(P),
b=pr([P[0]+F[0]/1500,P[1]+F[1]/1500,P[2]+F[2]/1500]);g.strokeStyle='#2ca02c';g.lineWidth=3;
g.setLineDash(l.estimated?[6,4]:[]);g.beginPath();g.moveTo(a[0],a[1]);g.lineTo(b[0],b[1]);g.stroke();g.setLineDash([]);}
tl.textContent=D.times[f].toFixed(3)+' s'+(D.events.some(e=>Math.abs(e-D.times[f])<0.006)?' (gait event)':'');
cv.dataset.frame=f;cv.dataset.model=JSON.stringify(D.model[f]);cv.dataset.segments=JSON.stringify(centres);}
sl.oninput=()=>{frame=+sl.value;draw();};
pb.onclick=()=>{if(timer){clearInterval(timer);timer=null;pb.textContent='play';return;}pb.textContent='pause';
timer=setInterval(()=>{frame=(frame+1)%D.times.length;sl.value=frame;draw();},1000*(D.times[1]-D.times[0]||0.01));};
cv.onmousedown=e=>{drag=[e.clientX,e.clientY,az,el];};window.onmouseup=()=>{drag=null;};
cv.onmousemove=e=>{if(!drag)return;az=drag[2]+(e.clientX-drag[0])/200;el=Math.max(-1.5,Math.min(1.5,drag[3]+(e.clientY-drag[1])/200));draw();};
draw();})();</script>"""


def trial_title(s):
    """The run's name (its output name: one per cycle), the trial file and the window."""
    trial = s.get("trial")
    motion = (s.get("files") or {}).get("motion") if isinstance(s.get("files"), dict) else None
    label = s.get("label") or (str(motion)[: -len("_rea.mot")] if motion and str(motion).endswith("_rea.mot") else "")
    w = s.get("window_s")
    window = f", {w[0]:.2f}–{w[1]:.2f} s" if isinstance(w, list) and len(w) == 2 and all(
        isinstance(x, (int, float)) for x in w) else ""
    name = f"{label} ({trial}{window})" if label and label != trial else f"{trial}{window}"
    return name


def plot_angles(plt, t, d, events):
    cols, rows, _ = d["mot"]
    time = column(cols, rows, "time")
    ik = d.get("ik_mot")
    t0, t1 = time[0], time[-1]
    if ik:
        ic, ir, ih = ik
        in_deg = ih.get("inDegrees", "yes").lower() != "no"
        keep = [r for r in ir if t0 - 1e-9 <= r[0] <= t1 + 1e-9]
        need(keep, t.ik_motion, f"no frame inside the REA's window {t0}–{t1} s")
        ik_time = [r[0] for r in keep]
    fig, axes = plt.subplots(3, 3, figsize=(13, 10), sharex=True)
    shown = []
    for ax, (base, sides) in zip(axes.flat, MAIN_COORDS):
        names = [base] if sides is None else [f"{base}_r", f"{base}_l"]
        for name, color in zip(names, ["tab:red", "tab:blue"] if sides else ["black"]):
            lab = "" if sides is None else (" right" if name.endswith("_r") else " left")
            if name in cols:
                ax.plot(time, column(cols, rows, name), color=color, lw=2, label="REA" + lab)
                shown.append(name)
            if ik and name in ic:
                j = ic.index(name)
                f = 1.0 if in_deg else 180.0 / math.pi
                ax.plot(ik_time, [r[j] * f for r in keep], color=color, lw=1.2, ls="--", alpha=0.8,
                        label="initial IK" + lab)
        add_events(ax, events, label=False)
        ax.set_title(base.replace("_", " "), fontsize=10)
        ax.set_ylabel("angle (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{t.s['trial']}: joint angles, " + ("initial IK (dashed) vs REA (solid)" if ik else
                 "REA (no initial IK motion at hand)") + "; vertical lines: heel strike (solid), toe-off (dotted)",
                 fontsize=11)
    fig.tight_layout()
    return png_bytes(fig), shown


def plot_grf(plt, t, d):
    cols, rows, _ = d["grf"]
    time = column(cols, rows, "time")
    events = {}
    fig, axes = plt.subplots(4, 1, figsize=(11, 11), sharex=True, gridspec_kw={"height_ratios": [2, 1, 1, 1]})
    for k, side in enumerate(d["loads"]):
        color = LOAD_COLORS[k % len(LOAD_COLORS)]
        fy = column(cols, rows, f"{side}_force_vy")
        events[side] = gait_events(time, fy)
        loaded = [v >= CONTACT_N for v in fy]
        raw = side
        side = d["load_label"][side]
        events[side] = events.pop(d["loads"][k])
        axes[0].plot(time, fy, color=color, lw=2, label=f"{side} vertical (y)")
        for comp, ls in (("vx", "--"), ("vz", ":")):
            name = f"{raw}_force_{comp}"
            if name in cols:
                axes[1].plot(time, column(cols, rows, name), color=color, ls=ls, lw=1.4,
                             label=f"{side} {'anterior-posterior (x)' if comp == 'vx' else 'medio-lateral (z)'}")
        # Centre of pressure and free moment only where the load is above the contact threshold:
        # an unloaded plate's COP means nothing.
        for comp, ls in (("px", "--"), ("pz", ":")):
            name = f"{raw}_point_{comp}"
            if name in cols:
                axes[2].plot(time, [v if on else float("nan") for v, on in zip(column(cols, rows, name), loaded)],
                             color=color, ls=ls, lw=1.4, label=f"{side} COP {comp[1]}")
        if f"{raw}_torque_y" in cols:
            axes[3].plot(time, [v if on else float("nan") for v, on in zip(column(cols, rows, f"{raw}_torque_y"), loaded)],
                         color=color, lw=1.4, label=f"{side} free moment (y)")
        hs, to = events[side]
        axes[0].plot(hs, [CONTACT_N] * len(hs), "v", color=color, ms=9, label=f"{side} heel strike")
        axes[0].plot(to, [CONTACT_N] * len(to), "^", color=color, ms=9, mfc="white", label=f"{side} toe-off")
    for ax in axes:
        add_events(ax, events, label=False)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[0].axhline(CONTACT_N, color="gray", lw=0.8, ls="--")
    axes[0].set_ylabel("vertical ground reaction (N)")
    axes[1].set_ylabel("horizontal ground reaction (N)")
    axes[2].set_ylabel("centre of pressure (m)")
    axes[3].set_ylabel("free moment (N·m)")
    axes[3].set_xlabel("time (s)")
    axes[0].set_title(f"{trial_title(t.s)}: ground reactions the REA applies (lab axes, y up); events where "
                      f"the vertical load crosses {CONTACT_N:g} N; COP and free moment where loaded", fontsize=9)
    fig.tight_layout()
    return png_bytes(fig), events


def signed_percent(p):
    half = 0.5 * (p["upper"] - p["lower"])
    return 100.0 * (p["calibrated"] - p["initial"]) / half if half > 0 else 0.0


def plot_params(plt, t, d):
    params = d["params"]
    groups = []
    for p in params:
        if p["group"] not in groups:
            groups.append(p["group"])
    fig, axes = plt.subplots(len(groups), 1, figsize=(12, 2.3 * len(groups) + 1), squeeze=False)
    cmap = plt.get_cmap("tab10")
    for k, (ax, g) in enumerate(zip(axes[:, 0], groups)):
        ps = [p for p in params if p["group"] == g]
        ys = [signed_percent(p) for p in ps]
        ax.bar(range(len(ps)), ys, color=cmap(k % 10), width=0.8)
        ax.axhline(100, color="black", ls="--", lw=0.9)
        ax.axhline(-100, color="black", ls="--", lw=0.9)
        ax.axhline(0, color="gray", lw=0.6)
        ax.set_ylim(-115, 115)
        ax.set_xlim(-0.7, len(ps) - 0.3)
        ax.set_ylabel("change (% of\nhalf the bound range)", fontsize=8)
        ax.set_title(f"{g}: {len(ps)} parameters, largest |change| {max(abs(y) for y in ys):.1f} % "
                     f"({ps[max(range(len(ps)), key=lambda i: abs(ys[i]))]['variable']})", fontsize=9)
        if len(ps) <= 45:
            ax.set_xticks(range(len(ps)))
            ax.set_xticklabels([p["variable"] for p in ps], rotation=60, ha="right", fontsize=6)
        else:
            ax.set_xlabel("parameter (in the order of the table)", fontsize=8)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle(f"{t.s['trial']}: calibrated parameters, change from the initial model; dashed lines = bounds",
                 fontsize=11)
    fig.tight_layout()
    return png_bytes(fig)


def summary_table(s):
    rms_mm, ik = s.get("rms_mm", {}), s.get("ik_rms_mm", {}) or {}
    rows = ["<table><tr><th class=l>segment</th><th>REA RMS (mm)</th><th>initial IK RMS (mm)</th></tr>"]
    for g in ALL_GROUPS:
        if g in rms_mm:
            rows.append(f"<tr><td class=l>{g}</td>{cell('rms_mm.' + g, rms_mm.get(g))}"
                        f"{cell('ik_rms_mm.' + g, ik.get(g)) if g in ik else '<td>—</td>'}</tr>")
    rows.append("</table>")
    return "\n".join(rows)


def figures_table(s):
    items = [("max_mm", "largest marker error (mm)"),
             ("residual_max_force_N", "REA pelvis residual, max |F| (N)"),
             ("residual_max_moment_Nm", "REA pelvis residual, max |M| (N·m)"),
             ("ik_residual_rms_force_N", "inverse dynamics of the IK motion: residual RMS |F| (N)"),
             ("ik_residual_rms_moment_Nm", "inverse dynamics of the IK motion: residual RMS |M| (N·m)"),
             ("iterations", "solver iterations"), ("warm_start_iterations", "warm start iterations"),
             ("wall_time_s", "wall time (s)"), ("design_variables", "design variables"),
             ("frames", "frames"), ("dof", "degrees of freedom"), ("initial_cost", "initial cost"),
             ("final_cost", "final cost")]
    rows = ["<table><tr><th class=l>figure</th><th>value</th></tr>"]
    for key, label in items:
        if key in s:
            rows.append(f"<tr><td class=l>{esc(label)}</td>{cell(key, s[key], 4)}</tr>")
    for side, v in (s.get("hindfoot_best_case_rms_mm") or {}).items():
        rows.append(f"<tr><td class=l>hindfoot free-body best case, {esc(side)} (mm)</td>"
                    f"{cell('hindfoot_best_case_rms_mm.' + side, v, 4)}</tr>")
    for name, v in (s.get("hindfoot_rms_mm") or {}).items():
        rows.append(f"<tr><td class=l>{esc(name)} RMS (mm)</td>{cell('hindfoot_rms_mm.' + name, v, 4)}</tr>")
    if "termination" in s:
        rows.append(f"<tr><td class=l>termination</td><td class=l>{esc(s['termination'])}</td></tr>")
    rows.append("</table>")
    return "\n".join(rows)


def quality_section(s):
    """Convergence in words, variables on bounds, estimated loads, quality flags and every warning
    the run printed (summary.json schema 2; older summaries show what they have)."""
    out = ['<h2 id="quality">How good the result is</h2><table><tr><th class=l>item</th><th class=l>value</th></tr>']
    for key, label in (("warm_start", "warm start (the original REA's variables)"), ("solve", "enhanced solve")):
        v = s.get(key)
        if isinstance(v, dict):
            state = "converged" if v.get("converged") else "NOT converged"
            out.append(f"<tr><td class=l>{esc(label)}</td><td class=l>{state}: {esc(v.get('stop_reason', ''))}; "
                       f"{esc(v.get('iterations', '?'))} iterations, {esc(v.get('strategy', ''))}</td></tr>")
    q = s.get("quality") or {}
    if q:
        on = q.get("on_bounds", [])
        out.append(f"<tr><td class=l>variables on a bound</td><td class=l>{esc(q.get('variables_on_bounds', 0))}"
                   f"{': ' + esc(', '.join(on)) if on else ''}</td></tr>")
        if q.get("fell_back_to_state_only"):
            out.append("<tr><td class=l>result</td><td class=l>the state-only (original REA) solution: the "
                       "enhanced solve ended above its cost</td></tr>")
    cf = s.get("curve_fit")
    if isinstance(cf, dict):
        out.append(f"<tr><td class=l>Eq. 3's curves against the IK motion (RMS, worst coordinate)</td><td class=l>"
                   f"{fmt(cf.get('rotation_rms_deg'))} deg ({esc(cf.get('rotation', ''))}), "
                   f"{fmt(cf.get('translation_rms_mm'))} mm ({esc(cf.get('translation', ''))})</td></tr>")
    if s.get("ik_residual_com_drift_mm") is not None:
        out.append("<tr><td class=l>centre-of-mass drift the IK motion's residual force would cause, beyond what an "
                   f"initial state absorbs</td><td class=l>{fmt(s.get('ik_residual_com_drift_mm'))} mm</td></tr>")
    for l in s.get("loads", []):
        if l.get("kind") == "estimated":
            out.append(f"<tr><td class=l>estimated load (unmeasured stance)</td><td class=l>{esc(l['body'])} "
                       f"{l['interval_s'][0]:.2f}-{l['interval_s'][1]:.2f} s, mean vertical "
                       f"{l['mean_vertical_N']:.0f} N, peak {l['max_vertical_N']:.0f} N</td></tr>")
    out.append("</table>")
    flags = q.get("flags", [])
    out.append(f"<h3>Quality flags ({len(flags)})</h3>" + ("<ul>" + "".join(f"<li>{esc(f)}</li>" for f in flags) + "</ul>"
                                                          if flags else "<p class=note>none</p>"))
    warnings = s.get("warnings", [])
    out.append(f"<h3>Warnings the run printed ({len(warnings)})</h3>" + (
        "<ul>" + "".join(f"<li><code>{esc(w.get('code', ''))}</code> {esc(w.get('message', ''))}</li>" for w in warnings)
        + "</ul>" if warnings else "<p class=note>none</p>"))
    return "\n".join(out)


# summary.json `files` roles (include/rea/elim/outputs.hpp) to the suffixes this script keys by.
CONTRACT_SUFFIX = {
    "motion": "_rea.mot", "model_markers": "_rea_markers.trc", "marker_errors": "_rea_errors.csv",
    "residuals": "_residuals.sto", "ik_residuals": "_ik_residuals.sto", "ground_reactions": "_grf.sto",
    "report": "_report.txt", "parameters": "_parameters.csv", "calibrated_urdf": "_calibrated.urdf",
    "calibrated_markers": "_calibrated_markers.yaml", "joint_moments_per_kg": "_joint_moments_per_kg.sto",
    "ik_joint_moments_per_kg": "_ik_joint_moments_per_kg.sto", "joint_powers": "_joint_powers.sto",
    "ik_joint_powers": "_ik_joint_powers.sto", "measured_markers": "_measured_markers.trc", "ik_marker_errors": "_ik_errors.csv",
    "segment_frames": "_segments.sto"}

FILE_ROLES = {
    "_report.txt": "the run's text report", "_rea.mot": "REA coordinates (OpenSim, degrees)",
    "_rea_markers.trc": "model markers of the REA motion", "_rea_errors.csv": "marker errors per frame (mm)",
    "_residuals.sto": "REA pelvis residual", "_ik_residuals.sto": "pelvis residual of the IK motion's inverse dynamics",
    "_grf.sto": "applied ground reactions", "_parameters.csv": "calibrated parameters and bounds",
    "_calibrated.urdf": "calibrated model", "_calibrated_markers.yaml": "marker set of the calibrated model"}


def trial_report(run_dir, out_dir=None, summary_file=None, ik_motion=None):
    """Writes the trial's page and plots (for a joint run of several trials: one page per trial
    in OUT/<stem>/ and an index of them); returns the index.html path."""
    need(os.path.isdir(run_dir), run_dir, "missing (expected an rea_calibrate / rea_track output folder)")
    run_dir = os.path.abspath(run_dir)
    out_dir = os.path.abspath(out_dir or os.path.join(run_dir, "report"))
    spath = os.path.join(run_dir, summary_file or "summary.json")
    joint = read_json(spath) if summary_file is None else {}
    if isinstance(joint, dict) and "trial_summaries" in joint:
        need(isinstance(joint["trial_summaries"], list) and joint["trial_summaries"], spath,
             "'trial_summaries' is not a non-empty list of file names")
        need(ik_motion is None, spath, "--ik-motion with a joint run of several trials: pick one with --summary")
        pages = []
        for name in joint["trial_summaries"]:
            name = str(name)
            need(name.endswith("_summary.json") and "/" not in name, spath,
                 f"trial summary '{name}' is not a <name>_<trial>_summary.json beside it")
            stem = name[: -len("_summary.json")]
            pages.append((stem, render_trial(Trial(run_dir, name), os.path.join(out_dir, stem))))
        rows = ["<table id=trials><tr><th class=l>trial</th><th>all-marker RMS (mm)</th><th class=l>page</th></tr>"]
        for stem, (title, files, s) in pages:
            rows.append(f"<tr><td class=l>{esc(s['trial'])}</td>{cell('rms_mm.all', s['rms_mm'].get('all'))}"
                        f'<td class=l><a href="{esc(stem)}/index.html">{esc(title)}</a></td></tr>')
        body = (f"<p class=note>Joint run of {len(pages)} trials (mods {esc(joint.get('mods'))}, shared parameters "
                f"{esc(joint.get('shared_parameters'))}, {esc(joint.get('iterations'))} iterations, "
                f"{esc(joint.get('wall_time_s'))} s).</p>" + "\n".join(rows) + "</table>"
                f'<p class=note><a href="{esc(os.path.relpath(spath, out_dir))}">summary.json</a></p>')
        stage = Staging(out_dir)
        try:
            for stem, (_, files, _) in pages:
                os.makedirs(stage.path(stem))
                for name, data in files.items():
                    with open(os.path.join(stage.path(stem), name), "wb") as f:
                        f.write(data)
            with open(stage.path("index.html"), "w", encoding="utf-8") as f:
                f.write(page(f"REA joint run: {len(pages)} trials", body, spath))
            stage.commit()
        except BaseException:
            stage.abort()
            raise
        return os.path.join(out_dir, "index.html")
    title, files, _ = render_trial(Trial(run_dir, summary_file, ik_motion), out_dir)
    write_folder(out_dir, files)
    return os.path.join(out_dir, "index.html")


def render_trial(t, out_dir):
    """The page and plots of one trial, as {file name: bytes}; links relative to out_dir."""
    d = load_trial_data(t)
    plt = mpl()
    grf_png, events = plot_grf(plt, t, d)
    markers_png, seg_stats, members, group_source = plot_markers(plt, t, d, events)
    res_png = plot_residuals(plt, t, d, events)
    angles_png, shown = plot_angles(plt, t, d, events)
    plots = [("markers.png", markers_png, "marker error per segment over the cycle"),
             ("residuals.png", res_png, "pelvis residual force and moment"),
             ("angles.png", angles_png, "joint angles, initial IK vs REA"),
             ("grf.png", grf_png, "ground reactions and gait events")]
    if t.calibration and d["params"]:
        plots.append(("parameters.png", plot_params(plt, t, d), "parameter changes within their bounds"))
    kinetics_png = plot_joint_kinetics(plt, t, d, events) if d.get("jm") else None
    if kinetics_png:
        plots.append(("joint_kinetics.png", kinetics_png, "joint moments and powers per kg, REA vs IK inverse dynamics"))

    s = t.s
    title = f"REA {'calibration' if t.calibration else 'tracking'}: {trial_title(s)} (mods {s['mods']})"
    b = []
    b.append(f'<p class=note>Run folder <code>{esc(t.run_dir)}</code>; model {esc(s.get("model", "?"))}, '
             f'{esc(s.get("dof", "?"))} DOF, window {esc(s.get("window_s", "?"))} s, '
             f'{esc(s.get("frames", "?"))} frames; program {esc(t.program or "not recorded")}.</p>')
    b.append(f'<div id="summary" data-trial="{esc(s["trial"])}" data-mods="{esc(s["mods"])}" '
             f'data-calibration="{str(t.calibration).lower()}"></div>')
    b.append(quality_section(s))
    b.append("<h2>Marker error per segment</h2>" + summary_table(s))
    b.append('<table><tr><th class=l>segment (from the errors file)</th><th>markers</th><th>RMS over the '
             'cycle (mm)</th></tr>' + "".join(
                 f"<tr><td class=l>{g}</td><td>{len(members[g])}</td>{cell('errors_rms_mm.' + g, seg_stats.get(g))}</tr>"
                 for g in SEGMENTS) + "</table>")
    b.append(f"<p class=note>Segments of the markers from {esc(group_source)}; hindfoot = the foot markers "
             "other than the toe markers. The plot's lines are the RMS over each segment's markers at "
             "each frame.</p>")
    b.append(marker_table(t, d))
    b.append(img_tag(*plots[0]))
    b.append("<h2>Pelvis residuals</h2>" + figures_table(s))
    rr = ['<table><tr><th class=l>from the .sto files</th><th>REA</th><th>inverse dynamics of the IK motion</th></tr>']
    for what, off, unit in (("force", 1, "N"), ("moment", 4, "N·m")):
        rea_max = max(math.sqrt(sum(r[off + j] ** 2 for j in range(3))) for r in d["res"][1])
        ik_rms = (math.sqrt(sum(sum(r[off + j] ** 2 for j in range(3)) for r in d["ik_res"][1]) / len(d["ik_res"][1]))
                  if d["ik_res"] else None)
        rr.append(f"<tr><td class=l>{what}: REA max |·| at the frames, IK RMS |·| ({unit})</td>"
                  f"{cell('sto.residual_max_' + what, rea_max)}{cell('sto.ik_residual_rms_' + what, ik_rms)}</tr>")
    b.append("\n".join(rr) + "</table>")
    if not d["ik_res"]:
        b.append("<p class=note>This run has no <code>_ik_residuals.sto</code> (made by an older rea); "
                 "the comparison with inverse dynamics of the IK motion is missing.</p>")
    b.append(img_tag(*plots[1]))
    b.append("<h2>Joint angles</h2>")
    if t.ik_motion:
        b.append(f"<p class=note>Initial IK motion: <code>{esc(t.ik_motion)}</code></p>")
    else:
        b.append(f"<p class=note>{esc(t.ik_motion_note)}.</p>")
    b.append(img_tag(*plots[2]))
    b.append("<h2>Ground reactions and gait events</h2>")
    ev = ["<table><tr><th class=l>load</th><th>heel strikes (s)</th><th>toe-offs (s)</th></tr>"]
    for side, (hs, to) in events.items():
        ev.append(f'<tr><td class=l>{side}</td><td data-key="events.{side}.heel_strike" data-value="'
                  f'{esc(" ".join(f"{x:.4f}" for x in hs))}">{esc(", ".join(f"{x:.3f}" for x in hs) or "—")}</td>'
                  f'<td data-key="events.{side}.toe_off" data-value="{esc(" ".join(f"{x:.4f}" for x in to))}">'
                  f'{esc(", ".join(f"{x:.3f}" for x in to) or "—")}</td></tr>')
    b.append("\n".join(ev) + "</table>")
    b.append(events_table(s))
    b.append(img_tag(*plots[3]))
    b.append("<h2>The trial in 3D</h2>" + view3d(t, d, events))
    b.append("<h2>Joint moments and powers</h2>")
    b.append("<p class=note>Net joint moments and powers per kg of body mass: inverse dynamics of the REA's "
             "motion with the calibrated model and the loads it applied (estimated ones included), against "
             "plain inverse dynamics of the initial IK motion with the loads as measured (what a lab gets "
             "without the REA).</p>" + joint_kinetics_table(t, d))
    if kinetics_png:
        b.append(img_tag("joint_kinetics.png", kinetics_png, "joint moments and powers per kg"))
    if t.calibration and not d["params"]:
        b.append("<h2>Calibrated parameters</h2><p class=note>The parameter table is empty: these mods "
                 "calibrate no model parameter (Mod 4 is off).</p>")
    if t.calibration and d["params"]:
        params = d["params"]
        b.append("<h2>Calibrated parameters</h2>")
        gt = ["<table><tr><th class=l>group</th><th>parameters</th><th>mean % of bound used</th>"
              "<th>max % of bound used</th><th>at the bound (≥ 99 %)</th></tr>"]
        for g in dict.fromkeys(p["group"] for p in params):
            ps = [p["percent_of_bound_used"] for p in params if p["group"] == g]
            gt.append(f"<tr><td class=l>{esc(g)}</td><td>{len(ps)}</td>{cell('params.' + g + '.mean', sum(ps) / len(ps))}"
                      f"{cell('params.' + g + '.max', max(ps))}<td>{sum(1 for x in ps if x >= 99)}</td></tr>")
        b.append("\n".join(gt) + "</table>")
        b.append(img_tag(*plots[4]))
        rows = ["<details><summary>every parameter</summary><table><tr><th class=l>variable</th><th class=l>group</th>"
                "<th>initial</th><th>calibrated</th><th>lower</th><th>upper</th><th>% of bound used</th></tr>"]
        for p in params:
            rows.append(f"<tr><td class=l>{esc(p['variable'])}</td><td class=l>{esc(p['group'])}</td>"
                        + "".join(f"<td>{p[k]:.6g}</td>" for k in ("initial", "calibrated", "lower", "upper"))
                        + f"<td>{p['percent_of_bound_used']:.3g}</td></tr>")
        b.append("\n".join(rows) + "</table></details>")
    # Links to the trial's files, relative to the page.
    links = []
    entries = [(t.summary_path, "the run's figures")] + [(t.files[suf], role) for suf, role in FILE_ROLES.items()
                                                         if suf in t.files]
    known = {os.path.basename(p) for p, _ in entries}
    # Any other file of this trial (<stem>_*), and in a joint set the shared model's (<name>_calibrated*).
    prefixes = [t.stem + "_"]
    if "_parameters.csv" in t.files:
        prefixes.append(os.path.basename(t.files["_parameters.csv"])[: -len("_parameters.csv")] + "_calibrated")
    entries += [(os.path.join(t.run_dir, f), "") for f in sorted(os.listdir(t.run_dir))
                if any(f.startswith(x) for x in prefixes) and f not in known and not f.endswith("_summary.json")
                and os.path.isfile(os.path.join(t.run_dir, f))]
    for p, role in entries:
        rel = os.path.relpath(p, out_dir)
        links.append(f'<li><a href="{esc(rel)}" data-file="{esc(os.path.basename(p))}">{esc(os.path.basename(p))}</a>'
                     + (f" — {esc(role)}" if role else "") + "</li>")
    if t.ik_motion:
        links.append(f'<li><a href="{esc(os.path.relpath(t.ik_motion, out_dir))}">initial IK motion '
                     f'({esc(os.path.basename(t.ik_motion))})</a></li>')
    b.append("<h2>Files</h2><ul>" + "".join(links) + "</ul>")
    b.append("<p class=note>Plots as PNG beside this page: " + ", ".join(
        f'<a href="{n}">{n}</a>' for n, _, _ in plots) + ".</p>")

    files = {name: data for name, data, _ in plots}
    files["index.html"] = page(title, "\n".join(b), t.summary_path).encode("utf-8")
    return title, files, s


# --------------------------------------------------------------------------- IK and scale steps

def events_around_window(s):
    """Rows (foot, event, time, time minus the window's start) of the summary's gait events: each
    foot's last strike and last foot off at or before the window's start, and those inside it."""
    w, ev = s.get("window_s"), s.get("gait_events")
    if not (isinstance(w, list) and len(w) == 2 and isinstance(ev, list)):
        return []
    t0, t1 = w
    rows, last = [], {}
    for e in sorted((e for e in ev if isinstance(e, dict) and isinstance(e.get("time_s"), (int, float))),
                    key=lambda e: e["time_s"]):
        if e["time_s"] <= t0 + 1e-6:
            last[(e.get("foot"), e.get("event"))] = e
        elif e["time_s"] <= t1 + 1e-6:
            rows.append(e)
    return sorted(last.values(), key=lambda e: e["time_s"]) + rows


def events_table(s):
    """The gait events just before the window and inside it: what the window was cut from."""
    rows = events_around_window(s)
    if not rows:
        return "<p class=note>No gait events from the foot markers in this summary.</p>"
    w0 = s["window_s"][0]
    out = ["<table id=events-around-window><tr><th class=l>foot</th><th class=l>event</th><th>time (s)</th>"
           "<th>from the window's start (s)</th></tr>"]
    for e in rows:
        rel = e["time_s"] - w0
        out.append(f'<tr class="{"before" if rel <= 1e-6 else "inside"}"><td class=l>{esc(e.get("foot"))}</td>'
                   f'<td class=l>{esc(e.get("event"))}</td>{cell("event.time_s", e["time_s"])}'
                   f'<td>{rel:+.3f}</td></tr>')
    return ("<p class=note>Window " + esc(s.get("window", "")) + ". The events just before it (each foot's last "
            "strike and foot off at or before its start) and inside it, from the feet's markers:</p>"
            + "\n".join(out) + "</table>")


def warnings_list(s):
    w = s.get("warnings") or []
    return f"<h2>Warnings the step printed ({len(w)})</h2>" + (
        "<ul>" + "".join(f"<li><code>{esc(x.get('code', ''))}</code> {esc(x.get('message', ''))}</li>" for x in w)
        + "</ul>" if w else "<p class=note>none</p>")


def files_list(s, sdir, out_dir):
    items = []
    for role, name in (s.get("files") or {}).items():
        path = os.path.normpath(os.path.join(sdir, str(name)))
        items.append(f'<li><a href="{esc(os.path.relpath(path, out_dir))}" data-role="{esc(role)}">{esc(name)}</a>'
                     f" — {esc(role)}</li>")
    return "<h2>Files</h2><ul>" + "".join(items) + "</ul>"


def step_file(s, sdir, role, spath):
    files = s.get("files") or {}
    need(isinstance(files, dict) and role in files, spath, f"'files' names no '{role}'")
    return os.path.normpath(os.path.join(sdir, str(files[role])))


def plot_ik_errors(plt, s, path, spath):
    """Per-frame RMS per segment group from the errors file, the groups from the summary's markers."""
    cols, rows = read_csv_table(path, "time")
    seg = {m["name"]: m.get("segment") for m in s.get("markers", []) if isinstance(m, dict)}
    t = [to_float(path, n + 2, r[0]) for n, r in enumerate(rows)]
    fig, ax = plt.subplots(figsize=(11, 4.2))
    for g in SEGMENTS:
        idx = [i for i, c in enumerate(cols) if c.endswith("_mm") and seg.get(c[:-3]) == g]
        if not idx:
            continue
        ys = [rms([to_float(path, n + 2, r[i]) if r[i] not in ("", "nan", "NaN") else float("nan") for i in idx])
              for n, r in enumerate(rows)]
        ax.plot(t, ys, label=f"{g} ({len(idx)})")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("RMS marker error (mm)")
    ax.set_title(f"IK marker error per segment: {os.path.basename(str(s.get('trial')))}, {s['window_s'][0]:.2f}–"
                 f"{s['window_s'][1]:.2f} s (against the raw markers)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), title="segment (markers)")
    fig.tight_layout()
    return png_bytes(fig)


def plot_ik_angles(plt, s, path):
    cols, rows, _ = read_storage(path)
    t = column(cols, rows, "time")
    names = [(n + ("_r" if sides else ""), n) for n, sides in MAIN_COORDS if (n + ("_r" if sides else "")) in cols]
    fig, axes = plt.subplots(3, 3, figsize=(12, 7.5), sharex=True)
    for ax, (c, base) in zip(axes.flat, names):
        ax.plot(t, column(cols, rows, c), label="right" if c.endswith("_r") else None)
        left = c[:-2] + "_l"
        if c.endswith("_r") and left in cols:
            ax.plot(t, column(cols, rows, left), label="left")
            ax.legend(fontsize=7)
        ax.set_title(base, fontsize=9)
        ax.grid(alpha=0.3)
    fig.supxlabel("time (s)")
    fig.supylabel("angle (deg)")
    fig.suptitle(f"IK joint angles: {os.path.basename(str(s.get('trial')))}")
    fig.tight_layout()
    return png_bytes(fig)


def render_ik(s, spath, out_dir):
    sdir = os.path.dirname(spath)
    plt = mpl()
    errors_png = plot_ik_errors(plt, s, step_file(s, sdir, "marker_errors", spath), spath)
    angles_png = plot_ik_angles(plt, s, step_file(s, sdir, "motion", spath))
    title = f"IK: {os.path.basename(str(s.get('trial')))}, {s['window_s'][0]:.2f}–{s['window_s'][1]:.2f} s"
    b = [f'<p class=note>{esc(s.get("program"))}; model <code>{esc(s.get("model_file"))}</code>, marker set '
         f'<code>{esc(s.get("marker_set_file"))}</code>; {esc(s.get("frames"))} frames solved in '
         f'{fmt(s.get("solve_time_s"))} s, {esc(s.get("unconverged_frames"))} unconverged.</p>']
    pm = s.get("force_plate_mass") or {}
    if pm.get("mass_kg") is not None:
        b.append(f'<p class=note>Model mass {fmt(s.get("model_mass_kg"))} kg; the force plates say '
                 f'{fmt(pm["mass_kg"])} kg over {pm.get("samples_used")} of {pm.get("samples_total")} samples '
                 "(those where every foot on the ground is on a plate).</p>")
    b.append("<h2>Marker error per segment</h2><table id=ik-segments><tr><th class=l>segment</th><th>RMS (mm)</th>"
             "<th>max (mm)</th><th>worst frame RMS (mm)</th>" + ("<th>RMS against the filtered markers (mm)</th>"
                                                               if s.get("target_rms_mm") else "") + "</tr>")
    for g, v in (s.get("rms_mm") or {}).items():
        tv = (s.get("target_rms_mm") or {}).get(g, {}).get("rms") if s.get("target_rms_mm") else None
        b.append(f"<tr><td class=l>{esc(g)}</td>{cell('rms_mm.' + g, v.get('rms'))}{cell('max_mm.' + g, v.get('max'))}"
                 f"{cell('worst_frame_rms_mm.' + g, v.get('worst_frame_rms'))}"
                 + (cell('target_rms_mm.' + g, tv) if s.get("target_rms_mm") else "") + "</tr>")
    b.append("</table>" + img_tag("ik_errors.png", errors_png, "IK marker error per segment over time"))
    rows = ["<details><summary>every marker</summary><table id=ik-markers><tr><th class=l>marker</th>"
            "<th class=l>segment</th><th>RMS (mm)</th><th>max (mm)</th><th>frames</th></tr>"]
    for m in sorted(s.get("markers", []), key=lambda m: -(m.get("rms_mm") or 0)):
        rows.append(f"<tr><td class=l>{esc(m['name'])}</td><td class=l>{esc(m.get('segment'))}</td>"
                    f"{cell('marker.' + m['name'], m.get('rms_mm'))}{cell('marker_max.' + m['name'], m.get('max_mm'))}"
                    f"<td>{esc(m.get('frames'))}</td></tr>")
    b.append("\n".join(rows) + "</table></details>")
    if s.get("best_case"):
        named = any(c.get("markers") for c in s["best_case"])
        b.append("<h2>Free-body best case</h2><p class=note>Each cluster's markers fitted as a free rigid body: "
                 "the best any model could track them.</p><table><tr><th class=l>cluster</th><th>best RMS (mm)</th>"
                 "<th>IK RMS (mm)</th>" + ("<th class=l>markers</th>" if named else "") + "</tr>" + "".join(
                     f"<tr><td class=l>{esc(c['name'])}</td>{cell('best.' + c['name'], c.get('best_rms_mm'))}"
                     f"{cell('best_ik.' + c['name'], c.get('ik_rms_mm'))}"
                     + (f"<td class=l>{esc(', '.join(c.get('markers', [])))}</td>" if named else "") + "</tr>"
                     for c in s["best_case"]) + "</table>")
    b.append("<h2>Stances and gait events</h2>" + events_table(s))
    st = s.get("stances") or []
    if st:
        b.append("<table id=stances><tr><th class=l>foot</th><th>from (s)</th><th>to (s)</th><th>lowest marker (m)</th>"
                 "<th class=l>measured</th><th>loaded share</th></tr>" + "".join(
                     f"<tr><td class=l>{esc(x['body'])}</td><td>{fmt(x['start_s'])}</td><td>{fmt(x['end_s'])}</td>"
                     f"<td>{fmt(x.get('floor_height_m'))}</td><td class=l>{'yes' if x.get('measured') else 'NO'}</td>"
                     f"<td>{fmt(x.get('loaded_share'))}</td></tr>" for x in st) + "</table>")
    ir = s.get("initial_residuals")
    if ir:
        b.append("<h2>The residual the IK motion leaves</h2><p class=note>Under the loads over the window (what the "
                 f"REA eliminates): mean force {esc(ir.get('mean_force_N'))} N "
                 f"({fmt(100 * (ir.get('mean_force_fraction_of_weight') or 0))} % of body weight), mean moment about "
                 f"the centre of mass {esc(ir.get('mean_moment_com_Nm'))} N·m, predicted centre-of-mass drift "
                 f"{fmt(ir.get('predicted_com_drift_mm'))} mm.</p>")
    b.append(img_tag("ik_angles.png", angles_png, "IK joint angles"))
    b.append(warnings_list(s) + files_list(s, sdir, out_dir))
    return title, {"ik_errors.png": errors_png, "ik_angles.png": angles_png,
                   "index.html": page(title, "\n".join(b), spath).encode("utf-8")}


def render_scale(s, spath, out_dir):
    sdir = os.path.dirname(spath)
    plt = mpl()
    res = [m for m in s.get("marker_residuals", []) if isinstance(m, dict)]
    # Two panels, each on its own scale: the prior offsets' residuals are often a hundred times
    # the calibrated ones, which a shared axis would flatten to nothing.
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
    for ax, key, label, colour in ((axes[0], "before_mm", "scaled model, prior offsets", "tab:blue"),
                                   (axes[1], "after_mm", "calibrated model and offsets", "tab:orange")):
        ax.bar(range(len(res)), [m.get(key) or 0 for m in res], 0.7, color=colour)
        ax.set_ylabel("distance (mm)")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3, axis="y")
    axes[1].set_xticks(range(len(res)))
    axes[1].set_xticklabels([m["name"] for m in res], rotation=90, fontsize=7)
    fig.suptitle(f"Scale: marker residuals, {os.path.basename(str(s.get('trial')))} (@: joint-centre targets)")
    fig.tight_layout()
    png = png_bytes(fig)
    title = f"Scale: {os.path.basename(str(s.get('trial')))} ({s.get('source')})"
    b = [f'<p class=note>{esc(s.get("program"))}; prior marker set <code>{esc(s.get("marker_set_file"))}</code>; '
         f'mass {fmt(s.get("mass_kg"))} kg ({esc(s.get("mass_source"))}), height {fmt(s.get("height_m"))} m; '
         f'{esc(s.get("frames_averaged"))} frames averaged; subject heading {fmt(s.get("heading_deg"))}° from the '
         "configured forward axis.</p>"]
    checks = s.get("plausibility") or []
    bad = [c for c in checks if not c.get("plausible")]
    b.append(f"<h2>Lengths and their checks ({len(bad)} implausible)</h2><table id=scale-lengths><tr><th class=l>length"
             "</th><th>measured (m)</th><th>generic (m)</th><th class=l>kind</th><th class=l>plausible</th></tr>" + "".join(
                 f'<tr class="{"ok" if c.get("plausible") else "fail"}"><td class=l>{esc(c["name"])}</td>'
                 f"{cell('length.' + c['name'], c.get('measured_m'))}{cell('generic.' + c['name'], c.get('generic_m'))}"
                 f"<td class=l>{esc(c.get('kind'))}</td><td class=l>{'yes' if c.get('plausible') else 'NO'}</td></tr>"
                 for c in checks) + "</table>")
    b.append("<h2>Marker residuals</h2>" + img_tag("scale_residuals.png", png, "marker residuals before and after"))
    b.append("<details><summary>every marker</summary><table id=scale-markers><tr><th class=l>marker</th><th>before (mm)"
             "</th><th>after (mm)</th><th class=l>joint-centre target</th></tr>" + "".join(
                 f"<tr><td class=l>{esc(m['name'])}</td>{cell('before.' + m['name'], m.get('before_mm'))}"
                 f"{cell('after.' + m['name'], m.get('after_mm'))}<td class=l>{'yes' if m.get('virtual') else ''}</td></tr>"
                 for m in res) + "</table></details>")
    b.append(f"<p class=note>Offsets re-measured: {esc(', '.join(s.get('offsets_moved', [])) or 'none')}; priors "
             f"kept: {esc(', '.join(s.get('offsets_kept', [])) or 'none')}; markers of the trial not used: "
             f"{esc(', '.join(s.get('unused_markers', [])) or 'none')}.</p>")
    mf = s.get("motion_fit")
    if mf:
        b.append("<h2>Fit to the motion trial (no static trial)</h2><p class=note>"
                 f"span {esc(mf.get('span_s'))} s, {esc(mf.get('frames'))} frames ({esc(mf.get('frames_skipped'))} "
                 f"skipped), {esc(mf.get('iterations'))} iterations, {'converged' if mf.get('converged') else 'NOT converged'}"
                 f"; {esc(mf.get('standing_note'))}</p><table id=scale-motion-fit><tr><th class=l>segment</th>"
                 "<th>RMS (mm)</th></tr>" + "".join(f"<tr><td class=l>{esc(g)}</td>{cell('fit.' + g, v)}</tr>"
                                                   for g, v in (mf.get("rms_mm") or {}).items()) + "</table>")
    b.append("<h2>Segments</h2><table id=scale-segments><tr><th class=l>body</th><th>mass (kg)</th></tr>" + "".join(
        f"<tr><td class=l>{esc(x['body'])}</td>{cell('mass.' + x['body'], x.get('mass_kg'))}</tr>"
        for x in s.get("segments", [])) + "</table>")
    b.append(warnings_list(s) + files_list(s, sdir, out_dir))
    return title, {"scale_residuals.png": png, "index.html": page(title, "\n".join(b), spath).encode("utf-8")}


def step_report(summary_path, out_dir=None):
    """The page of an IK or scale step from its summary (default: a report/ folder beside it,
    report/<summary stem>/ when the folder holds several)."""
    spath = os.path.abspath(summary_path)
    s = read_json(spath)
    need(isinstance(s, dict) and s.get("step") in ("ik", "scale"), spath,
         "expected an rea_ik or rea_scale summary ('step': ik or scale)")
    need(isinstance(s.get("window_s"), list) or s["step"] == "scale", spath, "'window_s' missing")
    stem = os.path.basename(spath)[: -len("_summary.json")] if spath.endswith("_summary.json") else "step"
    out_dir = os.path.abspath(out_dir or os.path.join(os.path.dirname(spath), "report", stem))
    title, files = (render_ik if s["step"] == "ik" else render_scale)(s, spath, out_dir)
    write_folder(out_dir, files)
    return os.path.join(out_dir, "index.html")


# --------------------------------------------------------------------------- batch index

STEP_KEYS = {"id": str, "subject": str, "step": str, "status": str}


def read_batch(batch_dir):
    path = os.path.join(batch_dir, "batch.json")
    b = read_json(path)
    need(isinstance(b, dict), path, "expected a JSON object {manifest, started, finished, steps}")
    need(isinstance(b.get("steps"), list), path, "no 'steps' list")
    for k, st in enumerate(b["steps"]):
        where = f"steps[{k}]"
        need(isinstance(st, dict), path, f"{where} is not an object")
        for key, typ in STEP_KEYS.items():
            need(isinstance(st.get(key), typ), path, f"{where}: '{key}' missing or not a string")
        need(st["step"] in ("scale", "ik", "calibrate", "track"), path,
             f"{where}: step '{st['step']}', expected scale, ik, calibrate or track")
        need(st["status"] in ("done", "skipped", "failed", "blocked", "not_run"), path,
             f"{where}: status '{st['status']}', expected done, skipped, failed, blocked or not_run")
        for key in ("trial", "task", "reason", "log", "out_dir", "summary"):
            need(st.get(key) is None or isinstance(st.get(key), str), path, f"{where}: '{key}' is not a string or null")
        need(st.get("seconds") is None or isinstance(st.get("seconds"), (int, float)), path,
             f"{where}: 'seconds' is not a number")
    return path, b


def infer_trial_task(batch_dir, steps, st, summary, k):
    prov = summary.get("provenance") or {}
    files = {f.get("role"): f.get("path") for f in prov.get("files") or [] if isinstance(f, dict)}
    motion = files.get(f"trials[{k}].initial_motion" if k is not None else "initial_motion")
    if motion:
        where = os.path.dirname(os.path.abspath(os.path.join(batch_dir, motion)))
        for other in steps:
            if other["step"] == "ik" and other.get("out_dir") and \
                    os.path.abspath(os.path.join(batch_dir, other["out_dir"])) == where:
                return other.get("trial"), other.get("task")
    tasks = {o.get("task") for o in steps if o["subject"] == st["subject"] and o.get("task")}
    return None, (tasks.pop() if len(tasks) == 1 else None)


def mean_sd(xs):
    xs = [x for x in xs if isinstance(x, (int, float)) and x == x]
    if not xs:
        return None, None, 0
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else None
    return m, sd, len(xs)


def task_of(st):
    return st.get("task") or "(no task)"


def tasks_in(entries):
    """The paper's order: walking, running, then any other task."""
    return sorted({task_of(st) for st, _, _, _ in entries}, key=lambda x: ({"walking": 0, "running": 1}.get(x, 2), x))


def table2_html(entries, table_id):
    """Table 2's layout over `entries`: segments down; per task the REA's mean ± SD (n) and the
    initial IK's (data-ik-task cells)."""
    tasks = tasks_in(entries)
    out = [f"<table id={table_id}><tr><th class=l>segment</th>" +
           "".join(f"<th>{esc(t)}</th><th>{esc(t)} IK</th>" for t in tasks) + "</tr>"]

    def td(attr, task, g, key):
        m, sd, n = mean_sd([(s.get(key) or {}).get(g) for st, s, _, _ in entries if task_of(st) == task])
        txt = "—" if m is None else f"{m:.2f} ± {sd:.2f}" if sd is not None else f"{m:.2f} (n=1)"
        return (f'<td {attr}="{esc(task)}" data-segment="{g}" data-mean="{"" if m is None else repr(m)}" '
                f'data-sd="{"" if sd is None else repr(sd)}" data-n="{n}">{esc(txt)}</td>')

    for g in SEGMENTS + ["all"]:
        out.append(f"<tr><td class=l>{g}</td>" + "".join(td("data-task", t, g, "rms_mm") + td("data-ik-task", t, g, "ik_rms_mm")
                                                       for t in tasks) + "</tr>")
    counts = {t: sum(1 for st, _, _, _ in entries if task_of(st) == t) for t in tasks}
    out.append("<tr><td class=l>trials</td>" + "".join(f'<td data-task="{esc(t)}" data-trials="{counts[t]}" colspan=2>'
                                                      f"{counts[t]}</td>" for t in tasks) + "</tr></table>")
    return out


CSV_FIELDS = (["id", "trial", "subject", "task", "step", "status", "mods"]
              + [f"rms_mm_{g}" for g in ALL_GROUPS] + ["max_mm"]
              + [f"ik_rms_mm_{g}" for g in ALL_GROUPS]
              + ["residual_max_force_N", "residual_max_moment_Nm", "ik_residual_rms_force_N",
                 "ik_residual_rms_moment_Nm", "iterations", "warm_start_iterations", "wall_time_s",
                 "hindfoot_best_case_right_mm", "hindfoot_best_case_left_mm",
                 "right_hindfoot_rms_mm", "left_hindfoot_rms_mm", "converged", "stop_reason", "warnings",
                 "quality_flags", "variables_on_bounds", "seconds", "summary"])


def run_health(s):
    """(converged, stop reason, warnings as 'code: message' lines, quality flags) of a summary."""
    solve = s.get("solve") if isinstance(s.get("solve"), dict) else {}
    q = s.get("quality") if isinstance(s.get("quality"), dict) else {}
    warnings = [f"{w.get('code', '')}: {w.get('message', '')}" for w in (s.get("warnings") or []) if isinstance(w, dict)]
    return s.get("converged"), solve.get("stop_reason") or s.get("termination", ""), warnings, list(q.get("flags") or [])


def csv_row(st, s):
    row = {"id": st["id"], "trial": st.get("trial") or s.get("trial", ""), "subject": st["subject"],
           "task": st.get("task") or "", "step": st["step"], "status": st["status"], "mods": s.get("mods", ""),
           "summary": st.get("summary") or "", "seconds": st.get("seconds", "")}
    for g in ALL_GROUPS:
        row[f"rms_mm_{g}"] = (s.get("rms_mm") or {}).get(g)
        row[f"ik_rms_mm_{g}"] = (s.get("ik_rms_mm") or {}).get(g)
    for k in ("max_mm", "residual_max_force_N", "residual_max_moment_Nm", "ik_residual_rms_force_N",
              "ik_residual_rms_moment_Nm", "iterations", "warm_start_iterations", "wall_time_s"):
        row[k] = s.get(k)
    bc = s.get("hindfoot_best_case_rms_mm") or {}
    row["hindfoot_best_case_right_mm"], row["hindfoot_best_case_left_mm"] = bc.get("right"), bc.get("left")
    hr = s.get("hindfoot_rms_mm") or {}
    row["right_hindfoot_rms_mm"], row["left_hindfoot_rms_mm"] = hr.get("right_hindfoot"), hr.get("left_hindfoot")
    converged, stop, warnings, flags = run_health(s)
    row.update(converged=converged, stop_reason=stop, warnings=" | ".join(warnings), quality_flags=" | ".join(flags),
               variables_on_bounds=(s.get("quality") or {}).get("variables_on_bounds") if isinstance(s.get("quality"), dict) else None)
    return {k: ("" if v is None else v) for k, v in row.items()}


def batch_report(batch_dir):
    batch_dir = os.path.abspath(batch_dir)
    need(os.path.isdir(batch_dir), batch_dir, "missing (expected a batch folder with batch.json)")
    bpath, b = read_batch(batch_dir)
    plt = mpl()
    trials = []  # (step, summary dict, trial page path or None, page error or None)
    problems = []
    for st in b["steps"]:
        # done, or skipped because its outputs were complete and up to date: both have a summary.
        if st["step"] not in ("calibrate", "track") or st["status"] not in ("done", "skipped"):
            continue
        if not st.get("summary"):
            if st["status"] == "done":
                problems.append((st, "done, but batch.json names no summary"))
            continue
        spath = os.path.join(batch_dir, st["summary"])
        try:
            s = read_json(spath)
            need(isinstance(s, dict), spath, "expected a JSON object")
            if "trial_summaries" in s:  # a joint run over several trials: one entry per trial
                need(isinstance(s["trial_summaries"], list), spath, "'trial_summaries' is not a list")
                parts = [os.path.join(os.path.dirname(spath), str(n)) for n in s["trial_summaries"]]
            else:
                parts = [spath]
            loaded = []
            for part in parts:
                ps = read_json(part)
                need(isinstance(ps, dict) and isinstance(ps.get("rms_mm"), dict), part,
                     "expected an REA summary.json with 'rms_mm'")
                loaded.append((part, ps))
        except InputError as e:
            problems.append((st, str(e)))
            continue
        for k, (part, ps) in enumerate(loaded):
            entry = dict(st)
            named = st.get("trials") if isinstance(st.get("trials"), list) else []
            if st["step"] == "calibrate" and len(named) == len(loaded) and isinstance(named[k], dict):
                # batch.json names a calibration's trials and tasks, in the run's order.
                entry["trial"], entry["task"] = named[k].get("trial"), named[k].get("task")
                if len(loaded) > 1:
                    entry["id"] = st["id"] + "/" + str(entry["trial"])
            elif len(loaded) > 1 or not entry.get("trial") or not entry.get("task"):
                # batch.json from before it named them: the IK step whose output folder holds
                # the run's initial motion, else the subject's one task.
                ik_trial, ik_task = infer_trial_task(batch_dir, b["steps"], st, ps, k if len(loaded) > 1 else None)
                entry["trial"] = entry.get("trial") if len(loaded) == 1 and entry.get("trial") else \
                    (ik_trial or str(ps.get("trial", "")))
                entry["task"] = entry.get("task") or ik_task
                entry["id"] = st["id"] + ("" if len(loaded) == 1 else "/" + entry["trial"])
            run_dir = os.path.dirname(part)
            sname = os.path.basename(part)
            page_path = os.path.join(run_dir, "report", "index.html") if sname == "summary.json" else \
                os.path.join(run_dir, "report", sname[: -len("_summary.json")], "index.html")
            err = None
            # Rebuilt whenever the run changed since its page was made, never left stale.
            if not page_is_current(page_path, part):
                try:
                    trial_report(run_dir, os.path.dirname(page_path), None if sname == "summary.json" else sname)
                except InputError as e:
                    err = str(e)
                    page_path = None
            trials.append((entry, ps, page_path, err))

    # The IK and scale steps' pages, from their summaries (rebuilt when the step's summary changed).
    step_pages = {}
    for st in b["steps"]:
        if st["step"] not in ("ik", "scale") or st["status"] not in ("done", "skipped") or not st.get("summary"):
            continue
        spath = os.path.join(batch_dir, st["summary"])
        stem = os.path.basename(spath)[: -len("_summary.json")]
        page_path = os.path.join(os.path.dirname(spath), "report", stem, "index.html")
        try:
            if not page_is_current(page_path, spath):
                step_report(spath, os.path.dirname(page_path))
            step_pages[st["id"]] = page_path
        except InputError as e:
            problems.append((st, str(e)))

    # The paper's order: walking, running, then any other task.
    tasks = sorted({st.get("task") or "(no task)" for st, _, _, _ in trials},
                   key=lambda x: ({"walking": 0, "running": 1}.get(x, 2), x))
    table = {}
    for task in tasks:
        for g in SEGMENTS + ["all"]:
            table[(task, g)] = mean_sd([(s["rms_mm"] or {}).get(g) for st, s, _, _ in trials
                                        if (st.get("task") or "(no task)") == task])
    # Table 2 layout, tracked trials apart from calibration trials (a calibration fits the
    # model to its own trials): segments down, per task the REA and the IK it started from.
    tracked = [e for e in trials if e[0]["step"] == "track"]
    calibrated = [e for e in trials if e[0]["step"] == "calibrate"]
    h = ["<p class=note>Mean ± SD across trials (sample SD) of the RMS marker error per segment (mm), "
         "from the track and calibrate steps' summary.json files; beside each task, the same figure of the "
         "initial IK motion the REA started from (<code>ik_rms_mm</code>).</p>"]
    if tracked:
        h += ["<h3>Tracked trials (rea_track, the calibrated model)</h3>", *table2_html(tracked, "table2")]
    if calibrated:
        h += ["<h3>Calibration trials (rea_calibrate, the model fitted to them)</h3>",
              *table2_html(calibrated, "table2-calibration")]

    # Fig. 4 style: grouped bars per segment, one bar per task, SD as error bars.
    fig, ax = plt.subplots(figsize=(11, 5))
    width = 0.8 / max(1, len(tasks))
    cmap = plt.get_cmap("tab10")
    for k, task in enumerate(tasks):
        xs = [i + (k - (len(tasks) - 1) / 2) * width for i in range(len(SEGMENTS))]
        ms = [table[(task, g)][0] or 0 for g in SEGMENTS]
        sds = [table[(task, g)][1] if table[(task, g)][1] is not None else float("nan") for g in SEGMENTS]
        n = max(table[(task, g)][2] for g in SEGMENTS)
        low = [min(m, sd) if sd == sd else float("nan") for m, sd in zip(ms, sds)]  # no bar below 0 mm
        # One trial has no SD: no error bars then (an all-NaN error bar is drawn as nothing anyway).
        err = [low, sds] if any(sd == sd for sd in sds) else None
        ax.bar(xs, ms, width, yerr=err, capsize=3, color=cmap(k), label=f"{task} (n = {n} trials)")
    ax.set_xticks(range(len(SEGMENTS)))
    ax.set_xticklabels(SEGMENTS)
    ax.set_xlabel("segment")
    ax.set_ylabel("RMS marker error (mm), mean ± SD across trials")
    ax.set_ylim(bottom=0)
    ax.set_title("RMS marker error of the REA per segment and task")
    ax.grid(alpha=0.3, axis="y")
    if tasks:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), title="task")
    fig.tight_layout()
    bars = png_bytes(fig)

    if not trials:  # nothing to tabulate: say so, not empty tables and an empty chart
        h = ["<p class=note id=no-trials>No calibrate or track step of this batch has a summary "
             "(none finished): no marker-error table. The failures below say why.</p>"]
    title = "REA batch: " + os.path.basename(batch_dir)
    body = [f'<p class=note>Manifest <code>{esc(b.get("manifest"))}</code>; started {esc(b.get("started"))}, '
            f'finished {esc(b.get("finished"))}; {len(b["steps"])} steps: '
            + ", ".join(f"{n} {k}" + (" (up to date)" if k == "skipped" else "")
                        for k in ("done", "skipped", "failed", "blocked", "not_run")
                        for n in [sum(1 for st in b["steps"] if st["status"] == k)] if n)
            + ".</p>",
            "<h2>RMS marker error per segment (Table 2 layout)</h2>", *h,
            *([img_tag("segments.png", bars, "RMS marker error per segment and task")] if trials else [])]
    fails = [st for st in b["steps"] if st["status"] in ("failed", "blocked")]
    body.append(f"<h2>Failures ({len(fails)})</h2>")
    if fails or problems:
        rows = ["<table id=failures><tr><th class=l>step</th><th class=l>status</th><th class=l>reason</th>"
                "<th class=l>log</th></tr>"]
        for st in fails:
            log = (f'<a href="{esc(st["log"])}">{esc(st["log"])}</a>' if st.get("log") else "—")
            rows.append(f'<tr class=fail data-step="{esc(st["id"])}"><td class=l>{esc(st["id"])}</td>'
                        f'<td class=l>{esc(st["status"])}</td><td class=l>{esc(st.get("reason") or "(no reason given)")}</td>'
                        f"<td class=l>{log}</td></tr>")
        for st, why in problems:
            rows.append(f'<tr class=fail data-step="{esc(st["id"])}"><td class=l>{esc(st["id"])}</td>'
                        f"<td class=l>done (unusable)</td><td class=l>{esc(why)}</td><td class=l>"
                        + (f'<a href="{esc(st["log"])}">{esc(st["log"])}</a>' if st.get("log") else "—") + "</td></tr>")
        body.append("\n".join(rows) + "</table>")
    else:
        body.append("<p class=ok>No step failed.</p>")
    body.append("<h2>Trials</h2><table id=trials><tr><th class=l>trial</th><th class=l>subject</th><th class=l>task</th>"
                "<th class=l>step</th><th>mods</th><th>all RMS (mm)</th><th>hindfoot RMS (mm)</th>"
                "<th>max residual |F| (N)</th><th>time (s)</th><th class=l>converged, warnings, flags</th>"
                "<th class=l>page</th></tr>")
    for st, s, page_path, err in trials:
        link = (f'<a href="{esc(os.path.relpath(page_path, batch_dir))}">report</a>' if page_path
                else f'<span class=fail>no page: {esc(err)}</span>')
        converged, stop, warnings, flags = run_health(s)
        health = (f'<span class={"ok" if converged else "fail"}>{"converged" if converged else "not converged"}</span>'
                  f' ({esc(stop)}); {len(warnings)} warning(s), {len(flags)} flag(s)'
                  + (f"<details><summary>show</summary><ul>" + "".join(f"<li>{esc(x)}</li>" for x in warnings + flags)
                     + "</ul></details>" if warnings or flags else ""))
        body.append(f'<tr data-step="{esc(st["id"])}"><td class=l>{esc(st.get("trial") or s.get("trial"))}</td>'
                    f'<td class=l>{esc(st["subject"])}</td><td class=l>{esc(st.get("task") or "—")}</td>'
                    f'<td class=l>{esc(st["step"])}</td><td>{esc(s.get("mods", ""))}</td>'
                    f'{cell("rms_mm.all", (s.get("rms_mm") or {}).get("all"))}'
                    f'{cell("rms_mm.hindfoot", (s.get("rms_mm") or {}).get("hindfoot"))}'
                    f'{cell("residual_max_force_N", s.get("residual_max_force_N"))}'
                    f'{cell("wall_time_s", s.get("wall_time_s"))}'
                    f'<td class=l data-warnings="{len(warnings)}" data-flags="{len(flags)}">{health}</td>'
                    f'<td class=l>{link}</td></tr>')
    body.append("</table>")
    pages = dict(step_pages)
    for st, _, page_path, _ in trials:
        if page_path and st["id"] not in pages:
            pages[st["id"]] = page_path
    body.append("<h2>All steps</h2><table id=steps><tr><th class=l>step</th><th class=l>status</th>"
                "<th>seconds</th><th class=l>log</th><th class=l>page</th></tr>" + "".join(
                    f'<tr data-step="{esc(st["id"])}"><td class=l>{esc(st["id"])}</td><td class=l>{esc(st["status"])}</td>'
                    f'<td>{esc(fmt(st.get("seconds")))}</td><td class=l>'
                    + (f'<a href="{esc(st["log"])}">log</a>' if st.get("log") else "—") + "</td><td class=l>"
                    + (f'<a href="{esc(os.path.relpath(pages[st["id"]], batch_dir))}">{esc(st["step"])} page</a>'
                       if st["id"] in pages else "—") + "</td></tr>"
                    for st in b["steps"]) + "</table>")
    body.append('<p class=note><a href="summaries.csv">summaries.csv</a>: every summary figure, one row per trial; '
                '<a href="batch.json">batch.json</a>.</p>')

    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=CSV_FIELDS, lineterminator="\n")
    w.writeheader()
    for st, s, _, _ in trials:
        w.writerow(csv_row(st, s))
    write_files_atomically({os.path.join(batch_dir, "index.html"): page(title, "\n".join(body)).encode("utf-8"),
                            os.path.join(batch_dir, "summaries.csv"): out.getvalue().encode("utf-8")})
    return os.path.join(batch_dir, "index.html")


# --------------------------------------------------------------------------- Table 3

TABLE3_ORDER = ["none", "1", "2", "3", "4", "12", "13", "14", "23", "24", "34", "123", "124", "134", "234", "1234"]


def table3_report(d):
    d = os.path.abspath(d)
    path = os.path.join(d, "table3.csv")
    head, rows = read_csv_table(path, "mods")
    for g in ALL_GROUPS:
        need(g in head, path, f"no '{g}' column (expected scripts/rea-table3.sh's table3.csv)")
    data = {}
    for n, r in enumerate(rows, start=2):
        rec = dict(zip(head, r))
        mods = rec["mods"]
        vals = {g: to_float(path, n, rec[g]) for g in ALL_GROUPS}
        extra = {k: rec.get(k, "") for k in ("residual_force_N", "residual_moment_Nm", "iterations", "time_s")}
        # The summary's unrounded figures where its folder is there (the CSV has 0.1 mm).
        spath = os.path.join(d, f"mods-{mods}", "summary.json")
        source = "table3.csv"
        if os.path.isfile(spath):
            s = read_json(spath)
            need(isinstance(s.get("rms_mm"), dict), spath, "no 'rms_mm' object")
            for g in ALL_GROUPS:
                v = s["rms_mm"].get(g)
                if isinstance(v, (int, float)):
                    need(abs(v - vals[g]) <= 0.051, spath,
                         f"rms_mm.{g} = {v} disagrees with table3.csv's {vals[g]} (line {n}); stale folder?")
                    vals[g] = float(v)
            source = f"mods-{mods}/summary.json"
        data[mods] = (vals, extra, source)
    order = [m for m in TABLE3_ORDER if m in data] + [m for m in data if m not in TABLE3_ORDER]
    missing = [m for m in TABLE3_ORDER if m not in data]

    md = ["Table 3 layout: RMS marker error (mm) per segment for each combination of the mods "
          "(from table3.csv, unrounded figures from mods-*/summary.json where present).", "",
          "| mods | " + " | ".join(ALL_GROUPS) + " | max residual N / N·m | iterations | time s |",
          "|---|" + "---|" * (len(ALL_GROUPS) + 3)]
    # The best of a column, as shown (0.1 mm): ties are all bold.
    best = {g: min(round(data[m][0][g], 1) for m in order) for g in ALL_GROUPS} if order else {}
    for m in order:
        vals, ex, _ = data[m]
        cells = [(f"**{vals[g]:.1f}**" if round(vals[g], 1) == best[g] else f"{vals[g]:.1f}") for g in ALL_GROUPS]
        md.append(f"| {m} | " + " | ".join(cells) + f" | {ex['residual_force_N']} / {ex['residual_moment_Nm']} | "
                  f"{ex['iterations']} | {ex['time_s']} |")
    md.append("")
    md.append("Bold: the lowest of the column.")
    if missing:
        md.append(f"Missing combinations (failed or not run; see DIR/mods-*.log): {', '.join(missing)}.")
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["mods"] + [f"rms_mm_{g}" for g in ALL_GROUPS] +
               ["residual_force_N", "residual_moment_Nm", "iterations", "time_s", "source"])
    for m in order:
        vals, ex, src = data[m]
        w.writerow([m] + [f"{vals[g]:.5g}" for g in ALL_GROUPS] +
                   [ex["residual_force_N"], ex["residual_moment_Nm"], ex["iterations"], ex["time_s"], src])

    plt = mpl()
    segs = SEGMENTS + ["all"]
    fig, ax = plt.subplots(figsize=(10, 0.45 * len(order) + 2.2))
    import numpy as np
    grid = np.array([[data[m][0][g] for g in segs] for m in order]) if order else np.zeros((0, len(segs)))
    im = ax.imshow(grid, aspect="auto", cmap="viridis_r")
    for i in range(grid.shape[0]):
        for j in range(grid.shape[1]):
            v = grid[i, j]
            bold = round(v, 1) == round(min(grid[:, j]), 1)
            ax.text(j, i, f"{v:.1f}", ha="center", va="center", fontsize=9,
                    color="white" if v > grid.min() + 0.6 * (grid.max() - grid.min()) else "black",
                    fontweight="bold" if bold else "normal")
    ax.set_xticks(range(len(segs)))
    ax.set_xticklabels(segs)
    ax.set_yticks(range(len(order)))
    ax.set_yticklabels([("original REA (none)" if m == "none" else f"mods {m}") for m in order])
    ax.set_xlabel("segment")
    ax.set_ylabel("combination of the mods")
    ax.set_title("RMS marker error (mm) for the 16 combinations of the mods (bold: best of the segment)")
    fig.colorbar(im, ax=ax, label="RMS marker error (mm)")
    fig.tight_layout()
    png = png_bytes(fig)
    write_files_atomically({os.path.join(d, "table3.md"): ("\n".join(md) + "\n").encode("utf-8"),
                            os.path.join(d, "table3_report.csv"): out.getvalue().encode("utf-8"),
                            os.path.join(d, "table3.png"): png})
    return [os.path.join(d, n) for n in ("table3.md", "table3_report.csv", "table3.png")]


# --------------------------------------------------------------------------- main

def main(argv):
    ap = argparse.ArgumentParser(prog="rea-report.py", description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("trial", help="one run's page and plots")
    p.add_argument("run_dir")
    p.add_argument("--out", help="output folder (default RUN_DIR/report)")
    p.add_argument("--summary", help="a trial's summary in a joint set (<name>_<trial>_summary.json)")
    p.add_argument("--ik-motion", help="the initial IK motion .mot (default: from summary.json's provenance)")
    p = sub.add_parser("step", help="an rea_ik or rea_scale step's page, from its summary")
    p.add_argument("summary")
    p.add_argument("--out", help="output folder (default: report/<summary stem> beside the summary)")
    p = sub.add_parser("batch", help="a batch run's index page and summaries.csv")
    p.add_argument("batch_dir")
    p = sub.add_parser("table3", help="scripts/rea-table3.sh's table as markdown, CSV and a plot")
    p.add_argument("dir")
    a = ap.parse_args(argv)
    try:
        if a.cmd == "trial":
            print(trial_report(a.run_dir, a.out, a.summary, a.ik_motion))
        elif a.cmd == "step":
            print(step_report(a.summary, a.out))
        elif a.cmd == "batch":
            print(batch_report(a.batch_dir))
        else:
            for f in table3_report(a.dir):
                print(f)
    except InputError as e:
        sys.stderr.write(f"rea-report: error: {e}\n")
        return 2
    except OSError as e:
        sys.stderr.write(f"rea-report: error: {e.filename or ''}: {e.strerror or e}\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
