#!/usr/bin/env python3
"""results-table.py OUT_DIR TABLE.md [--jobs N]: the new-lab table from the runs of
scripts/new-lab-table.sh. Reads each run's summary.json (the output contract: docs/outputs.md)
and its .run.json (exit status, wall time); writes one Markdown file with the date, the machine
and, per trial window, IK, original and enhanced REA, per-segment RMS, hindfoot against its best
case, convergence, quality flags, unmeasured stance, time, and whether the targets are met."""
import datetime
import json
import os
import platform
import subprocess
import sys

SEGMENTS = ["pelvis", "thigh", "shank", "foot", "arm", "trunk"]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def fmt(x, digits=2):
    return "–" if x is None else f"{x:.{digits}f}"


def hindfoot(s):
    """(REA, best case) per side, mm, from the summary's hindfoot figures."""
    out = []
    for side in ("right", "left"):
        rea = s.get("hindfoot_rms_mm", {}).get(f"{side}_hindfoot")
        best = s.get("hindfoot_best_case_rms_mm", {}).get(side)
        out.append((side, rea, best))
    return out


def targets(enh, orig):
    """The issue's targets on one window, as a list of failures (empty: all met)."""
    fails = []
    if enh is None:
        return ["no enhanced result"]
    a, ik = enh["rms_mm"]["all"], enh["ik_rms_mm"]["all"]
    if orig is not None and a > orig["rms_mm"]["all"] + 1e-9:
        fails.append("above the original REA")
    if a > ik + 3.0:
        fails.append(f"IK + {a - ik:.1f} mm")
    for side, rea, best in hindfoot(enh):
        if rea is not None and best is not None and rea - best > 1.0:
            fails.append(f"{side} hindfoot {rea - best:+.1f} mm over its best case")
    if max(enh["residual_max_force_N"], enh["residual_max_moment_Nm"]) >= 1e-10:
        fails.append("residuals")
    if any("beyond its limit" in f for f in enh["quality"]["flags"]) and a > 3 * ik:
        fails.append("diverged")
    return fails


def machine():
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        cpu = platform.processor()
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def commit():
    try:
        return subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "?"


def main():
    args = sys.argv[1:]
    jobs = 1
    if "--jobs" in args:
        i = args.index("--jobs")
        jobs = int(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        sys.exit("results-table.py: error: usage: results-table.py OUT_DIR TABLE.md [--jobs N]")
    out_dir, table = args
    names = sorted(n for n in os.listdir(out_dir)
                   if os.path.isdir(os.path.join(out_dir, n)) and not n.endswith("_tuned"))
    lines = [
        "# The REA on every shared trial, from one new-lab config",
        "",
        f"Written by `scripts/new-lab-table.sh` on {datetime.date.today()} (commit {commit()}), {machine()}; "
        f"{jobs} run(s) at a time. Every window runs from `config/new_lab.yaml` (its copies in "
        "`config/new_lab/` differ only in files, axes and window); models from `rea_scale` on the motion "
        "trial itself. RMS of marker distance errors against the raw markers, mm; IK is the REA's own "
        "initial motion over the window. Targets: enhanced at or below original and within IK + 3 mm, "
        "each hindfoot within 1 mm of its free-body best case, residuals below 1e-10, nothing diverged.",
        "",
        "| trial | window | IK | original | enhanced | "
        + " | ".join(SEGMENTS) + " | hindfoot R / best | hindfoot L / best | converged (orig, enh) "
        "| flags | unmeasured stance | residual max | time orig / enh (s) | targets |",
        "|" + "---|" * (17 + len(SEGMENTS) - 6),
    ]
    notes = []
    built = set()
    for name in names:
        for v in ("enhanced", "original"):
            sm = load(os.path.join(out_dir, name, v, "summary.json"))
            if sm:
                built.add(str((sm.get("provenance") or {}).get("commit", "?")))
    if built:
        lines[2] += " Runs made by the build(s) " + ", ".join(sorted(built)) + " (each summary.json's provenance)."
    for name in names:
        enh = load(os.path.join(out_dir, name, "enhanced", "summary.json"))
        orig = load(os.path.join(out_dir, name, "original", "summary.json"))
        run_e = load(os.path.join(out_dir, name, "enhanced.run.json")) or {}
        run_o = load(os.path.join(out_dir, name, "original.run.json")) or {}
        if enh is None:
            lines.append(f"| {name} | – | – | – | exit {run_e.get('exit_status', '?')} |"
                         + " – |" * (len(SEGMENTS) + 9) + " no result |")
            log = os.path.join(out_dir, name, "enhanced.log")
            if os.path.exists(log):
                err = [l.strip() for l in open(log) if "error:" in l]
                if err:
                    notes.append(f"- {name}: {err[-1]}")
            continue
        seg = " | ".join(fmt(enh["rms_mm"].get(g)) for g in SEGMENTS)
        hf = hindfoot(enh)
        hf_cells = " | ".join(f"{fmt(r)} / {fmt(b)}" for _, r, b in hf)
        conv = f"{'yes' if orig and orig['converged'] else 'no'}, {'yes' if enh['converged'] else 'no'}"
        est = [l for l in enh["loads"] if l["kind"] == "estimated"]
        est_cell = "; ".join(f"{l['body']} {l['interval_s'][0]:.2f}-{l['interval_s'][1]:.2f} s" for l in est) or "none"
        flags = enh["quality"]["flags"]
        res = max(enh["residual_max_force_N"], enh["residual_max_moment_Nm"])
        fails = targets(enh, orig)
        lines.append(
            f"| {name} | {enh['window_s'][0]:.2f}-{enh['window_s'][1]:.2f} | {fmt(enh['ik_rms_mm']['all'])} | "
            f"{fmt(orig['rms_mm']['all']) if orig else '–'} | **{fmt(enh['rms_mm']['all'])}** | {seg} | {hf_cells} | "
            f"{conv} | {len(flags)} | {est_cell} | {res:.1e} | "
            f"{fmt(run_o.get('wall_s'), 0)} / {fmt(run_e.get('wall_s'), 0)} | {'met' if not fails else '; '.join(fails)} |")
        if flags:
            notes.append(f"- {name}: {len(flags)} quality flag(s), e.g. \"{flags[0]}\"")
        reg = [w["message"] for w in enh["warnings"] if w["code"] == "registration"]
        if reg:
            notes.append(f"- {name}: {reg[-1]}")
    tuned = [n for n in sorted(os.listdir(out_dir)) if n.endswith("_tuned")]
    if tuned:
        lines += ["", "The shipped hand-tuned configs (`config/rea_walking_subject01.yaml`, "
                  "`config/rea_running_subject02.yaml`: static-trial models, refined marker offsets, "
                  "tuned role weights) beside the new-lab figures of the same cycles:", "",
                  "| config | window | IK | enhanced | hindfoot R / best | hindfoot L / best | converged | time (s) |",
                  "|---|---|---|---|---|---|---|---|"]
        for n in tuned:
            s = load(os.path.join(out_dir, n, "summary.json"))
            r = load(os.path.join(out_dir, n + ".run.json")) or {}
            if s is None:
                lines.append(f"| {n} | – | – | exit {r.get('exit_status', '?')} | – | – | – | – |")
                continue
            hf_cells = " | ".join(f"{fmt(a)} / {fmt(b)}" for _, a, b in hindfoot(s))
            lines.append(f"| {n} | {s['window_s'][0]:.2f}-{s['window_s'][1]:.2f} | {fmt(s['ik_rms_mm']['all'])} | "
                         f"{fmt(s['rms_mm']['all'])} | {hf_cells} | {'yes' if s['converged'] else 'no'} | "
                         f"{fmt(r.get('wall_s'), 0)} |")
    if notes:
        lines += ["", "Notes from the runs' own warnings and flags:", ""] + notes
    os.makedirs(os.path.dirname(table) or ".", exist_ok=True)
    tmp = table + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, table)


if __name__ == "__main__":
    main()
