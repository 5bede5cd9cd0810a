#!/usr/bin/env python3
"""Writes tests/fixtures/lab2/: a trial "from another lab" made from rea_synth's synthetic subject.

The lab: Z up, walking along +Y, X to the subject's right (rea: lab_frame {up: Z, forward: Y});
the lab origin is 0.3 m to the left of and 1.0 m behind the subject's start. Markers are a
Plug-in-Gait-style set (models/pig_markers.yaml) labelled with a subject prefix ("Lab2:LASI"),
in mm, floating-point storage (POINT:SCALE < 0), 100 Hz, written with ezc3d (PyPI).

  static.c3d  rea_synth's static.trc (standing), no analogs.
  walk.c3d    rea_synth's walk.trc from WALK_START_S on (the file keeps its time: the header's
              first frame is WALK_START_S * 100 + 1), and two force platforms of type 2 (Fx Fy Fz
              Mx My Mz about the transducer, N and N mm, 1000 Hz): plate 1 under the right foot,
              plate 2 under the left, each a 0.5 m x 3.0 m strip either side of the walking line
              (an instrumented walkway: each plate sees every stance of its foot in the trial).

The ground reactions are made up, not dynamics: rea_synth's gait is a Fourier series whose right
heel strike is at phase 0 of a PERIOD_S cycle, so stance is taken as phase 0-0.6 for the right
foot and 0.5-1.1 for the left. During a stance the vertical force is a double hump
A (sin(pi s) + 0.4 sin(3 pi s)), s = 0..1 over the stance, with A chosen so that the two feet's
vertical forces average exactly body weight over a gait cycle (the mass check); the
fore-aft force brakes then propels (0.15 BW peak), the medio-lateral force is 0.04 BW medial;
the centre of pressure moves linearly from the heel marker to the toe marker of that foot at
mid-stance, on the plate surface (z = 0); no free moment. Conventions as in
include/rea/io/c3d.hpp: the channels are the load on the subject in plate axes (z down into the
plate, corner 1 in the plate's +x+y quadrant, counter-clockwise about z), ORIGIN is the working
surface centre relative to the transducer origin in plate axes (z < 0: surface above it).

Inputs: the rea_synth output directory (static.trc, walk.trc, walk_truth.mot), made by
  rea_model --height 1.78 --mass 80 --sex male --back 1bjm --out DIR/truth.urdf
  rea_synth --urdf DIR/truth.urdf --markers models/pig_markers.yaml --out DIR --seed 7 \\
            --cycles 2.05 --static-frames 50 --landmarks-from config/scale_lab2.yaml
Usage: python3 scripts/make_lab_fixture.py SYNTH_DIR [OUT_DIR]   (needs: pip install ezc3d numpy)
walk_truth.mot is copied unchanged.
"""
import math
import os
import sys

import numpy as np

PREFIX = "Lab2:"
MASS_KG = 80.0
G = 9.80665
PERIOD_S = 1.1          # rea_synth's gait cycle (SyntheticOptions::period_s)
WALK_START_S = 0.8      # walk.c3d starts here (keeps the fixture small)
ANALOG_PER_FRAME = 10   # 1000 Hz at 100 Hz points
STANCE = {"R": (0.0, 0.6), "L": (0.5, 1.1)}   # phase of heel strike, toe-off
HUMP = 0.4
SURFACE_ORIGIN_MM = np.array([0.0, 0.0, -40.0])  # ORIGIN: surface centre from the transducer
LAB_OFFSET_MM = np.array([300.0, -1000.0, 0.0])  # model origin in the lab

# Lab from model: lab X = model Z (right), lab Y = model X (forward), lab Z = model Y (up).
LAB_FROM_MODEL = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def read_trc(path):
    """(names, times s, points mm: frames x markers x 3) from rea_synth's TRC (mm)."""
    with open(path) as f:
        lines = f.read().splitlines()
    units = lines[2].split("\t")[4].strip()
    assert units == "mm", f"{path}: expected mm, got {units}"
    names = [n for n in lines[3].split("\t")[2:] if n.strip()]
    rows = [list(map(float, l.split("\t"))) for l in lines[5:] if l.strip()]
    data = np.array(rows)
    times = data[:, 1]
    points = data[:, 2:].reshape(len(rows), len(names), 3)
    return names, times, points


def to_lab(points_mm):
    return points_mm @ LAB_FROM_MODEL.T + LAB_OFFSET_MM


def new_c3d(names, points_lab_mm, first_frame):
    import ezc3d
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [100.0]
    c["parameters"]["POINT"]["LABELS"]["value"] = tuple(PREFIX + n for n in names)
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c["parameters"]["POINT"]["SCALE"]["value"] = [-0.1]
    c["header"]["points"]["first_frame"] = first_frame - 1   # ezc3d counts from 0
    pts = np.ones((4, len(names), points_lab_mm.shape[0]))
    pts[:3] = points_lab_mm.transpose(2, 1, 0)
    c["data"]["points"] = pts
    return c


def stances(t0, t1):
    """(side, heel-strike time) of every stance overlapping [t0, t1], in time order."""
    out = []
    for k in range(-2, int(t1 / PERIOD_S) + 2):
        for side, (a, b) in STANCE.items():
            hs = (k + a) * PERIOD_S
            if hs + (b - a) * PERIOD_S > t0 and hs <= t1 + 1e-9:
                out.append((side, hs))
    return sorted(out, key=lambda x: x[1])


def plates_and_loads(names, times, lab_mm):
    """One plate per stance: channels (6 per plate x samples), corners (3 x 4 x plates, mm) and
    the sides the plates are under."""
    n_samples = len(times) * ANALOG_PER_FRAME
    t_analog = times[0] + np.arange(n_samples) / (100.0 * ANALOG_PER_FRAME)
    duration = (STANCE["R"][1] - STANCE["R"][0]) * PERIOD_S
    bw = MASS_KG * G
    # Two stances per cycle: 2 A duration (2/pi)(1 + HUMP/3) = bw PERIOD_S.
    amp = bw * PERIOD_S / (2.0 * duration * (2.0 / math.pi) * (1.0 + HUMP / 3.0))
    # Plate axes in the lab: x = lab X, y = lab -Y, z = lab -Z (down).
    R = np.column_stack([[1.0, 0, 0], [0, -1.0, 0], [0, 0, -1.0]])
    half_x, half_y = 250.0, 300.0
    plan = stances(times[0], times[-1])
    channels = np.zeros((6 * len(plan), n_samples))
    corners = np.zeros((3, 4, len(plan)))
    for p, (side, hs) in enumerate(plan):
        heel, toe = names.index(side + "HEE"), names.index(side + "TOE")
        lateral = 1.0 if side == "R" else -1.0  # lab +X is the subject's right
        loaded = [(k, (t - hs) / duration) for k, t in enumerate(t_analog) if 0.0 <= t - hs < duration]
        cops = []
        for k, s in loaded:   # the centre of pressure runs from the heel to the toe marker
            f = min(int(round((t_analog[k] - times[0]) * 100.0)), len(times) - 1)
            cop = lab_mm[f, heel] + s * (lab_mm[f, toe] - lab_mm[f, heel])
            cop[2] = 0.0
            cops.append(cop)
        # The plate: centred on the whole stance's centre-of-pressure path (as if the subject
        # had hit it), surface at z = 0.
        path = np.array(cops) if cops else np.zeros((1, 3))
        first, last = STANCE[side]
        mid = hs + 0.5 * duration   # where the foot is at mid-stance (may lie outside the file)
        f_mid = min(max(int(round((mid - times[0]) * 100.0)), 0), len(times) - 1)
        S = np.round(0.5 * (lab_mm[f_mid, heel] + lab_mm[f_mid, toe]) / 10.0) * 10.0
        S[2] = 0.0
        local = [(half_x, half_y), (-half_x, half_y), (-half_x, -half_y), (half_x, -half_y)]
        corners[:, :, p] = np.column_stack([S + R @ np.array([x, y, 0.0]) for x, y in local])
        assert (abs(path[:, 0] - S[0]) < half_x).all() and (abs(path[:, 1] - S[1]) < half_y).all(), \
            f"plate {p + 1}: the {side} foot's centre of pressure leaves the plate"
        O = S - R @ SURFACE_ORIGIN_MM           # transducer origin in the lab, mm
        for (k, s), cop in zip(loaded, cops):
            fz = amp * (math.sin(math.pi * s) + HUMP * math.sin(3.0 * math.pi * s))
            fy = -0.15 * bw * math.sin(2.0 * math.pi * s)      # braking, then propulsion
            fx = -lateral * 0.04 * bw * math.sin(math.pi * s)  # towards the midline
            Fp = R.T @ np.array([fx, fy, fz])
            r = R.T @ (cop - O) / 1000.0             # m, plate axes, from the transducer
            channels[6 * p:6 * p + 3, k] = Fp
            channels[6 * p + 3:6 * p + 6, k] = np.cross(r, Fp) * 1000.0   # N mm
        print(f"plate {p + 1}: {side} stance from {hs:.2f} s, centre ({S[0]:.0f}, {S[1]:.0f}) mm")
    for p in range(len(plan)):   # plates must not overlap
        for q in range(p):
            d = np.abs(corners[:, :, p].mean(axis=1) - corners[:, :, q].mean(axis=1))
            assert d[0] >= 2 * half_x or d[1] >= 2 * half_y, f"plates {q + 1} and {p + 1} overlap"
    return channels, corners, [side for side, _ in plan]


def write_walk(src, out):
    import ezc3d
    names, times, pts = read_trc(os.path.join(src, "walk.trc"))
    keep = times >= WALK_START_S - 1e-9
    times, pts = times[keep], pts[keep]
    first_frame = int(round(times[0] * 100.0)) + 1
    lab = to_lab(pts)
    c = new_c3d(names, lab, first_frame)
    channels, corners, sides = plates_and_loads(names, times, lab)
    n = len(sides)
    labels = [c + str(p + 1) for p in range(n) for c in ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]]
    units = ["N", "N", "N", "Nmm", "Nmm", "Nmm"] * n
    c["parameters"]["ANALOG"]["RATE"]["value"] = [100.0 * ANALOG_PER_FRAME]
    c["parameters"]["ANALOG"]["LABELS"]["value"] = tuple(labels)
    c["parameters"]["ANALOG"]["UNITS"]["value"] = tuple(units)
    c["parameters"]["ANALOG"]["SCALE"]["value"] = [1.0] * len(labels)
    c["parameters"]["ANALOG"]["OFFSET"]["value"] = [0] * len(labels)
    c["data"]["analogs"] = channels[np.newaxis]
    c.add_parameter("FORCE_PLATFORM", "USED", [n])
    c.add_parameter("FORCE_PLATFORM", "TYPE", [2] * n)
    c.add_parameter("FORCE_PLATFORM", "ZERO", [1, 0])
    c.add_parameter("FORCE_PLATFORM", "CHANNEL",
                    np.array([[6 * p + k + 1 for p in range(n)] for k in range(6)], dtype=np.float64))
    c.add_parameter("FORCE_PLATFORM", "CORNERS", corners)
    c.add_parameter("FORCE_PLATFORM", "ORIGIN", np.column_stack([SURFACE_ORIGIN_MM] * n))
    path = os.path.join(out, "walk.c3d")
    c.write(path)
    back = ezc3d.c3d(path)
    assert back["header"]["points"]["first_frame"] == first_frame - 1
    assert np.allclose(back["data"]["points"][:3], lab.transpose(2, 1, 0), atol=1e-2)
    assert np.allclose(back["data"]["analogs"][0], channels, rtol=1e-5, atol=1e-2)
    print(f"walk.c3d: {len(times)} frames from {times[0]:.2f} s, {channels.shape[1]} analog "
          f"samples; plates under " + ", ".join(f"{p + 1}: {s}" for p, s in enumerate(sides)))


def write_static(src, out):
    import ezc3d
    names, times, pts = read_trc(os.path.join(src, "static.trc"))
    c = new_c3d(names, to_lab(pts), 1)
    path = os.path.join(out, "static.c3d")
    c.write(path)
    back = ezc3d.c3d(path)
    assert np.allclose(back["data"]["points"][:3], to_lab(pts).transpose(2, 1, 0), atol=1e-2)
    print(f"static.c3d: {len(times)} frames, {len(names)} markers")


def write_truth(src, out):
    """rea_synth's walk_truth.mot without the rows before WALK_START_S (nrows adjusted)."""
    with open(os.path.join(src, "walk_truth.mot")) as f:
        lines = f.read().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    header, labels, rows = lines[:end + 1], lines[end + 1], lines[end + 2:]
    rows = [r for r in rows if r.strip() and float(r.split()[0]) >= WALK_START_S - 1e-9]
    header = [f"nRows={len(rows)}" if h.startswith("nRows=") else h for h in header]
    with open(os.path.join(out, "walk_truth.mot"), "w") as f:
        f.write("\n".join(header + [labels] + rows) + "\n")
    print(f"walk_truth.mot: {len(rows)} rows")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    src = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "lab2")
    os.makedirs(out, exist_ok=True)
    write_static(src, out)
    write_walk(src, out)
    write_truth(src, out)


if __name__ == "__main__":
    main()
