#!/usr/bin/env python3
"""Writes the small C3D fixtures in tests/fixtures/c3d/ and the values the C++ tests expect.

Two independent writers produce the Intel files:
  * float.c3d ... ezc3d (PyPI `ezc3d`): floating-point storage, 3 markers with a "Subj:" label
    prefix and one missing sample, 27 analog channels at 2 samples/frame, and four force
    platforms of types 1, 2, 3 and 4 whose channels encode loads chosen here (so the expected
    force, centre of pressure and free moment are the chosen loads, not a reader's output);
  * int.c3d ... the pure-Python `c3d` package: integer storage (POINT:SCALE = 0.25 mm), one
    missing sample, and two analog channels with ANALOG:OFFSET / SCALE / GEN_SCALE, one signed
    and one unsigned (per-channel ANALOG:FORMAT); their raw words are set here directly.
Neither writer produces DEC or MIPS files, so `convert()` below rewrites every number of an
Intel file (header words, parameter data, point and analog data) into DEC encoding (VAX
F-floating floats, little-endian integers) or MIPS encoding (big-endian), and the result is
checked against the Intel file with the `c3d` package's reader, which decodes DEC and MIPS.

Output: {float,int}_{intel,dec,mips}.c3d and expected.json (inputs of the writers).
Conventions for the force platforms are those documented in include/rea/io/c3d.hpp.

Usage: python3 scripts/make_c3d_fixtures.py [output_dir]   (needs: pip install ezc3d c3d numpy)
"""
import json
import math
import os
import struct
import sys

import numpy as np

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "c3d")

# ----------------------------------------------------------------------------------------------
# Force platform loads (lab frame: Z up; plates' z axis points down into the plate).
# ----------------------------------------------------------------------------------------------
N_SAMPLES = 12          # 6 frames x 2 analog samples per frame
HALF_W, HALF_L = 200.0, 300.0   # mm, plate half sizes along plate x and y


def plate_rotation(theta):
    x = np.array([math.cos(theta), math.sin(theta), 0.0])
    z = np.array([0.0, 0.0, -1.0])
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


PLATES = [  # type, surface centre (mm), heading of plate x axis, ORIGIN (mm)
    dict(type=1, centre=[300.0, 250.0, 0.0], theta=0.0, origin=[0.0, 0.0, 0.0]),
    dict(type=2, centre=[900.0, 250.0, 0.0], theta=math.pi / 2, origin=[1.5, -2.0, -40.0]),
    dict(type=3, centre=[300.0, -450.0, 0.0], theta=math.pi, origin=[120.0, 200.0, -45.0]),
    dict(type=4, centre=[900.0, -450.0, 0.0], theta=0.3, origin=[-0.8, 1.1, -38.0]),
]
CAL = np.eye(6) + 0.05 * np.array([[(r * 7 + c * 3) % 5 - 2 for c in range(6)] for r in range(6)])
CAL[0, 1] += 0.1   # make it clearly non-symmetric so storage order is tested


def load(p, k):
    """Chosen ground reaction on the subject for plate p at sample k: force (N), COP (m), free
    moment (N m), lab frame. Plate 0 is unloaded at sample 0."""
    if p == 0 and k == 0:
        return np.zeros(3), None, np.zeros(3)
    centre = np.array(PLATES[p]["centre"]) / 1000.0
    force = np.array([15.0 + 2 * k - 3 * p, -10.0 + k + 2 * p, 650.0 + 25 * k + 40 * p])
    cop = centre + np.array([0.002 * k - 0.01 + 0.005 * p, 0.003 * k - 0.02, 0.0])
    free = np.array([0.0, 0.0, 2.0 - 0.3 * k + 0.1 * p])
    return force, cop, free


def plate_channels(p, k):
    """Analog channel values that plate p (type 1-4) reports for load(p, k)."""
    spec = PLATES[p]
    R = plate_rotation(spec["theta"])
    S = np.array(spec["centre"]) / 1000.0
    origin = np.array(spec["origin"]) / 1000.0
    force, cop, free = load(p, k)
    Fp = R.T @ force
    Tzp = (R.T @ free)[2]
    t = spec["type"]
    if cop is None:
        return [0.0] * (8 if t == 3 else 6)
    if t == 1:
        c = R.T @ (cop - S)
        return [Fp[0], Fp[1], Fp[2], c[0] * 1000, c[1] * 1000, Tzp * 1000]
    offset = np.array([0.0, 0.0, origin[2]]) if t == 3 else origin
    O = S - R @ offset                      # transducer origin in the lab
    r = R.T @ (cop - O)                     # COP from the transducer origin, plate axes
    Mp = np.cross(r, Fp) + np.array([0.0, 0.0, Tzp])
    if t == 2:
        return list(Fp) + list(Mp * 1000)
    if t == 4:
        w = np.concatenate([Fp, Mp * 1000])
        return list(np.linalg.solve(CAL, w))
    a, b = origin[0], origin[1]
    dy, alpha, beta, gamma = Mp[2] / (2 * a), Mp[0] / (4 * b), Mp[1] / (4 * a), 3.0
    fz = Fp[2] / 4 + alpha * np.array([1, 1, -1, -1]) + beta * np.array([-1, 1, 1, -1]) \
        + gamma * np.array([1, -1, 1, -1])
    return [Fp[0] / 2, Fp[0] / 2, Fp[1] / 2 + dy, Fp[1] / 2 - dy] + list(fz)


def plate_corners(p):
    spec = PLATES[p]
    R = plate_rotation(spec["theta"])
    S = np.array(spec["centre"])
    local = [(HALF_W, HALF_L), (-HALF_W, HALF_L), (-HALF_W, -HALF_L), (HALF_W, -HALF_L)]
    return np.column_stack([S + R @ np.array([x, y, 0.0]) for x, y in local])  # 3 x 4, mm


# ----------------------------------------------------------------------------------------------
# float.c3d with ezc3d
# ----------------------------------------------------------------------------------------------
def make_float(path):
    import ezc3d
    rate, frames, per_frame = 100.0, 6, 2
    labels = ["Subj:RHEE", "Subj:LHEE", "Subj:SACR"]
    pts = np.zeros((3, len(labels), frames))
    for f in range(frames):
        for m in range(len(labels)):
            pts[:, m, f] = [100.0 * m + 10.5 * f, -50.25 + 3.0 * m - f, 900.0 + 0.125 * f * m]
    points = np.ones((4, len(labels), frames))
    points[:3] = pts
    points[:3, 1, 2] = np.nan   # LHEE missing in the third frame
    chan_labels, chan_units, analog = [], [], []
    for p, spec in enumerate(PLATES):
        names = (["fx12", "fx34", "fy14", "fy23", "fz1", "fz2", "fz3", "fz4"] if spec["type"] == 3
                 else ["Fx", "Fy", "Fz", "Px", "Py", "Tz"] if spec["type"] == 1
                 else ["Fx", "Fy", "Fz", "Mx", "My", "Mz"])
        units = (["N"] * 8 if spec["type"] == 3 else ["N", "N", "N", "mm", "mm", "Nmm"]
                 if spec["type"] == 1 else ["N", "N", "N", "Nmm", "Nmm", "Nmm"]
                 if spec["type"] == 2 else ["V"] * 6)
        chan_labels += [n + str(p + 1) for n in names]
        chan_units += units
        values = np.array([plate_channels(p, k) for k in range(N_SAMPLES)]).T
        analog += list(values)
    emg = [0.01 * k - 0.05 for k in range(N_SAMPLES)]
    chan_labels.append("EMG1")
    chan_units.append("V")
    analog.append(emg)
    analog = np.array(analog)
    # Round the inputs to float32 so the expected values are exactly what the file holds.
    analog32 = analog.astype(np.float32).astype(np.float64)
    points32 = points.astype(np.float32).astype(np.float64)

    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c["data"]["points"] = points32
    c["parameters"]["ANALOG"]["RATE"]["value"] = [rate * per_frame]
    c["parameters"]["ANALOG"]["LABELS"]["value"] = tuple(chan_labels)
    c["parameters"]["ANALOG"]["UNITS"]["value"] = tuple(chan_units)
    scales = [1.0] * (len(chan_labels) - 1) + [0.5]
    c["parameters"]["ANALOG"]["SCALE"]["value"] = scales
    c["data"]["analogs"] = analog32[np.newaxis]
    n = len(PLATES)
    channel = np.zeros((8, n), dtype=int)
    first = 1
    for p, spec in enumerate(PLATES):
        k = 8 if spec["type"] == 3 else 6
        channel[:k, p] = range(first, first + k)
        first += k
    corners = np.stack([plate_corners(p) for p in range(n)], axis=2)   # 3 x 4 x n
    origin = np.array([spec["origin"] for spec in PLATES]).T             # 3 x n
    cal = np.zeros((6, 6, n))
    cal[:, :, 3] = CAL
    c.add_parameter("FORCE_PLATFORM", "USED", [n])
    c.add_parameter("FORCE_PLATFORM", "TYPE", [spec["type"] for spec in PLATES])
    c.add_parameter("FORCE_PLATFORM", "ZERO", [1, 0])
    c.add_parameter("FORCE_PLATFORM", "CHANNEL", channel.astype(np.float64))
    c.add_parameter("FORCE_PLATFORM", "CORNERS", corners)
    c.add_parameter("FORCE_PLATFORM", "ORIGIN", origin)
    c.add_parameter("FORCE_PLATFORM", "CAL_MATRIX", cal)
    c.write(path)

    # Check the parameter layout survived the writer (first index fastest in the file).
    back = ezc3d.c3d(path)
    fp = back["parameters"]["FORCE_PLATFORM"]
    assert np.array_equal(np.array(fp["CHANNEL"]["value"]).reshape(8, n), channel)
    assert np.allclose(np.array(fp["CORNERS"]["value"]).reshape(3, 4, n), corners)
    assert np.allclose(np.array(fp["CAL_MATRIX"]["value"]).reshape(6, 6, n)[:, :, 3], CAL,
                       atol=1e-6)
    assert np.allclose(back["data"]["analogs"][0], analog32, atol=1e-6)

    plates = []
    for p, spec in enumerate(PLATES):
        forces, cops, frees = [], [], []
        for k in range(N_SAMPLES):
            f, cop, free = load(p, k)
            forces.append(list(f))
            cops.append(None if cop is None else list(cop))
            frees.append(list(free))
        plates.append(dict(type=spec["type"], channels=[int(x) for x in channel[:, p] if x],
                           corners_m=(plate_corners(p) / 1000.0).T.tolist(),
                           rotation=plate_rotation(spec["theta"]).tolist(),
                           force=forces, cop=cops, free_moment=frees))
    return dict(
        rate=rate, first_frame=1, frames=frames, labels=labels, units="mm", point_scale=-1.0,
        points_mm=[[None if np.isnan(points32[0, m, f]) else list(points32[:3, m, f])
                    for m in range(len(labels))] for f in range(frames)],
        analog_rate=rate * per_frame, analog_per_frame=per_frame, analog_labels=chan_labels,
        analog_units=chan_units, analogs=analog32.tolist(), plates=plates)


# ----------------------------------------------------------------------------------------------
# int.c3d with the c3d package, raw analog words set here
# ----------------------------------------------------------------------------------------------
INT_SCALE = 0.25   # mm per bit (a power of two: the writer truncates, so keep it exact)
ANALOG_RAW = {  # channel -> raw words per sample (unsigned ones above 32767 on purpose)
    0: [10 + 7 * k - 30 for k in range(12)],
    1: [40000 + 1000 * k for k in range(12)],
}
ANALOG_SCALE = [0.5, 0.25]
ANALOG_OFFSET = [10, 40000]          # the unsigned channel's offset is unsigned too
ANALOG_FORMAT = ["SIGNED", "UNSIGNED"]
GEN_SCALE = 2.0


def make_int(path):
    import c3d
    rate, frames, per_frame = 50.0, 4, 3
    labels = ["M1", "M2"]
    raw = np.zeros((frames, len(labels), 3), dtype=int)
    for f in range(frames):
        for m in range(len(labels)):
            raw[f, m] = [400 * m + 12 * f - 7, -3000 + 5 * f, 3600 + m * f]
    w = c3d.Writer(point_rate=rate, analog_rate=rate * per_frame, point_scale=INT_SCALE,
                   point_units="mm  ", gen_scale=GEN_SCALE)
    w.set_point_labels(labels)
    w.set_analog_labels(["EMG1", "PRESS"])
    w.set_analog_scales(ANALOG_SCALE)
    w.set_analog_offsets([ANALOG_OFFSET[0], ANALOG_OFFSET[1] - 65536])
    w.analog_group.add_str("FORMAT", "per-channel format", "SIGNED  UNSIGNED", 8, 2)
    w.analog_group.add_str("UNITS", "units", "V  kPa", 3, 2)
    # An object array, so numpy does not try to broadcast points against analogs.
    batch = np.empty((frames, 2), dtype=object)
    for f in range(frames):
        pts = np.zeros((len(labels), 5))
        pts[:, :3] = raw[f] * INT_SCALE
        pts[:, 3] = 0.0
        if f == 1:
            pts[0, 3] = -1.0     # M1 missing in the second frame
        batch[f, 0] = pts
        batch[f, 1] = np.zeros((2, per_frame))
    w.add_frames(batch)
    with open(path, "wb") as h:
        w.write(h)
    # Set the raw analog words ourselves.
    data = bytearray(open(path, "rb").read())
    start = (struct.unpack_from("<H", data, 16)[0] - 1) * 512
    frame_words = 4 * len(labels) + 2 * per_frame
    for f in range(frames):
        for s in range(per_frame):
            for ch in (0, 1):
                off = start + 2 * (f * frame_words + 4 * len(labels) + s * 2 + ch)
                v = ANALOG_RAW[ch][f * per_frame + s]
                struct.pack_into("<h" if ch == 0 else "<H", data, off, v)
    open(path, "wb").write(bytes(data))
    analogs = [[(ANALOG_RAW[ch][k] - ANALOG_OFFSET[ch]) * ANALOG_SCALE[ch] * GEN_SCALE
                for k in range(frames * per_frame)] for ch in (0, 1)]
    return dict(
        rate=rate, first_frame=1, frames=frames, labels=labels, units="mm", point_scale=INT_SCALE,
        points_mm=[[None if (f == 1 and m == 0) else list(raw[f, m] * INT_SCALE)
                    for m in range(len(labels))] for f in range(frames)],
        analog_rate=rate * per_frame, analog_per_frame=per_frame, analog_labels=["EMG1", "PRESS"],
        analog_units=["V", "kPa"], analogs=analogs, plates=[])


# ----------------------------------------------------------------------------------------------
# Intel -> DEC / MIPS converter
# ----------------------------------------------------------------------------------------------
def vax_bytes(v):
    """IEEE value (exactly representable in float32) -> VAX F-floating bytes as stored."""
    if v == 0.0 or math.isnan(v):
        # VAX has no NaN; ezc3d writes NaN coordinates for missing points (their residual word
        # is -1, which is what marks them missing), so those become 0 here.
        return b"\x00\x00\x00\x00"
    m, e = math.frexp(abs(v))           # v = m * 2^e, 0.5 <= m < 1
    exp = e + 128
    frac = int(round(m * (1 << 24))) - (1 << 23)
    assert 0 < exp < 256 and 0 <= frac < (1 << 23), v
    w1 = (0x8000 if v < 0 else 0) | (exp << 7) | (frac >> 16)
    w2 = frac & 0xFFFF
    return struct.pack("<HH", w1, w2)


def convert(src, dst, target):
    """Rewrite an Intel C3D file's numbers in DEC (85) or MIPS (86) encoding."""
    d = bytearray(open(src, "rb").read())
    out = bytearray(d)

    def i16(off):
        v = struct.unpack_from("<h", d, off)[0]
        if target == "MIPS":
            struct.pack_into(">h", out, off, v)

    def f32(off):
        v = struct.unpack_from("<f", d, off)[0]
        out[off:off + 4] = vax_bytes(v) if target == "DEC" else struct.pack(">f", v)

    # Header block.
    for off in (2, 4, 6, 8, 10, 16, 18, 294, 296, 298, 300):
        i16(off)
    for off in [12, 20] + list(range(304, 376, 4)):
        f32(off)
    # Parameter section.
    pstart = (d[0] - 1) * 512
    out[pstart + 3] = 85 if target == "DEC" else 86
    p = pstart + 4
    while True:
        nlen = struct.unpack_from("b", d, p)[0]
        gid = struct.unpack_from("b", d, p + 1)[0]
        if nlen == 0 or gid == 0:
            break
        n = abs(nlen)
        off_field = p + 2 + n
        nxt = struct.unpack_from("<h", d, off_field)[0]
        i16(off_field)
        q = off_field + 2
        if gid > 0:
            typ = struct.unpack_from("b", d, q)[0]
            nd = d[q + 1]
            count = 1
            for k in range(nd):
                count *= d[q + 2 + k]
            at = q + 2 + nd
            for k in range(count):
                if typ == 2:
                    i16(at + 2 * k)
                elif typ == 4:
                    f32(at + 4 * k)
        if nxt == 0:
            break
        p = off_field + nxt
    # Data section.
    npts, analog_total = struct.unpack_from("<HH", d, 2)
    first, last = struct.unpack_from("<HH", d, 6)
    scale = struct.unpack_from("<f", d, 12)[0]
    dstart = (struct.unpack_from("<H", d, 16)[0] - 1) * 512
    frame_words = 4 * npts + analog_total
    for f in range(last - first + 1):
        for k in range(frame_words):
            at = dstart + (f * frame_words + k) * (4 if scale < 0 else 2)
            if scale >= 0:
                i16(at)
            elif k < 4 * npts and k % 4 == 0 and any(
                    math.isnan(struct.unpack_from("<f", d, at + 4 * j)[0]) for j in range(3)):
                # ezc3d marks a missing point by NaN coordinates (residual 0). VAX floats have
                # no NaN, so write the standard C3D form instead: zeros and residual -1.
                for j in range(3):
                    out[at + 4 * j:at + 4 * j + 4] = vax_bytes(0.0) if target == "DEC" \
                        else struct.pack(">f", 0.0)
                out[at + 12:at + 16] = vax_bytes(-1.0) if target == "DEC" \
                    else struct.pack(">f", -1.0)
            elif k < 4 * npts and k % 4 != 0 and math.isnan(
                    struct.unpack_from("<f", d, at - 4 * (k % 4))[0]):
                continue      # rest of a missing point, already written
            else:
                f32(at)
    open(dst, "wb").write(bytes(out))


def read_with_c3d_package(path):
    import c3d
    with open(path, "rb") as h:
        r = c3d.Reader(h)
        frames = [(np.array(p, dtype=float), np.array(a, dtype=float))
                  for _, p, a in r.read_frames(copy=True)]
        return r.header.frame_rate, r.point_used, frames


def check_same(a, b):
    ra, na, fa = read_with_c3d_package(a)
    rb, nb, fb = read_with_c3d_package(b)
    assert ra == rb and na == nb and len(fa) == len(fb), (a, b)
    for (pa, aa), (pb, ab) in zip(fa, fb):
        valid = pa[:, 3] >= 0       # coordinates of missing points are meaningless
        assert np.array_equal(valid, pb[:, 3] >= 0), (a, b)
        assert np.allclose(pa[valid], pb[valid], rtol=1e-6, atol=1e-6), (a, b)
        assert np.allclose(aa, ab, rtol=1e-6, atol=1e-6), (a, b)


def main():
    os.makedirs(OUT, exist_ok=True)
    expected = {}
    for base, make in (("float", make_float), ("int", make_int)):
        intel = os.path.join(OUT, base + "_intel.c3d")
        expected[base] = make(intel)
        for target in ("DEC", "MIPS"):
            dst = os.path.join(OUT, "%s_%s.c3d" % (base, target.lower()))
            convert(intel, dst, target)
            check_same(intel, dst)
    # Spot-check the VAX encoding against known bit patterns (1.0 = 0x4080 0x0000).
    assert vax_bytes(1.0) == b"\x80\x40\x00\x00"
    assert vax_bytes(-0.5) == b"\x00\xc0\x00\x00"
    with open(os.path.join(OUT, "expected.json"), "w") as h:
        json.dump(expected, h, indent=1)
        h.write("\n")
    print("wrote", sorted(os.listdir(OUT)))


if __name__ == "__main__":
    main()
