#!/usr/bin/env python3
"""Cross-check rea's OpenSim export against OpenSim itself (PyPI package opensim 4.6).

For every URDF (and its marker set, if given as URDF=MARKERS.yaml), rea_model --osim writes the
.osim; at seeded random states (q, u, udot; coupled coordinates following their couplings)
OpenSim's marker positions and its InverseDynamicsSolver's generalized forces are compared
with rea_dynamics (markers, and mass matrix times qdd plus bias), by max|a-b| / max|b|.
Then the exported .osim is mutated (an inertia product, a joint axis) and the same comparison
must fail, so the check is known to see such errors.

With --rea DIR (a finished rea_calibrate output directory and its output name), OpenSim's
inverse dynamics on <name>_rea_states.sto with the loads of <name>_grf_external_loads.xml
must leave the root (pelvis) generalized forces at rounding level at every frame.

    scripts/crosscheck_opensim.py --bin build --urdf models/rea_1bjm.urdf=models/rea_1bjm_markers.yaml
    scripts/crosscheck_opensim.py --bin build --rea out/rea_calibrate --name walk

Exit status 0 when everything passes, 1 when a check fails, 2 on a usage error.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

try:
    import opensim as osim
except ImportError:  # pragma: no cover - reported to the user
    sys.exit("crosscheck_opensim: opensim is not importable; run scripts/install-test-deps.sh")

GRAVITY = (0.0, -9.80665, 0.0)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))
    return r.stdout


def couplings(urdf):
    """(dependent, independent, multiplier, offset) of every <mimic>."""
    out = []
    for j in ET.parse(urdf).getroot().iter("joint"):
        m = j.find("mimic")
        if m is not None:
            out.append((j.get("name"), m.get("joint"), float(m.get("multiplier", "1")),
                        float(m.get("offset", "0"))))
    return out


def rea_state(exe, urdf, names, q, qd, markers):
    cmd = [exe, "--urdf", urdf, "--gravity=%r,%r,%r" % GRAVITY, "--coordinates=" + ",".join(names),
           "--q=" + ",".join(repr(float(x)) for x in q), "--qd=" + ",".join(repr(float(x)) for x in qd)]
    if markers:
        cmd.append("--markers=" + markers)
    return json.loads(run(cmd))


class OsimModel:
    """An .osim model with its coordinates addressable by name and u in coordinate order."""

    def __init__(self, path, external_loads=None):
        self.model = osim.Model(path)
        if external_loads:
            loads = osim.ExternalLoads(external_loads, True)
            data = loads.getDataFileName()
            if not os.path.isabs(data):  # the XML names its .sto relative to itself
                loads.setDataFileName(os.path.join(os.path.dirname(external_loads), data))
            self.model.addModelComponent(loads)
        self.state = self.model.initSystem()
        cs = self.model.getCoordinateSet()
        self.coords = {cs.get(k).getName(): cs.get(k) for k in range(cs.getSize())}
        self.u_index = self._u_index()
        self.solver = osim.InverseDynamicsSolver(self.model)

    def _u_index(self):
        s, out = self.state, {}
        for name, c in self.coords.items():
            s.updU().setToZero()
            c.setSpeedValue(s, 1.0)
            u = s.getU().to_numpy()
            out[name] = int(np.flatnonzero(u)[0])
        return out

    def set(self, names, q, u, t=0.0):
        s = self.state
        s.setTime(t)
        for n, v in zip(names, q):
            self.coords[n].setValue(s, float(v), False)
        for n, v in zip(names, u):
            self.coords[n].setSpeedValue(s, float(v))
        self.model.realizeVelocity(s)

    def constraint_error(self):
        """Largest position and velocity constraint error (the couplers) at the set state."""
        s = self.state
        qe, ue = s.getQErr().to_numpy(), s.getUErr().to_numpy()
        return float(max(np.max(np.abs(qe), initial=0.0), np.max(np.abs(ue), initial=0.0)))

    def markers(self):
        ms = self.model.getMarkerSet()
        return {ms.get(k).getName(): ms.get(k).getLocationInGround(self.state).to_numpy()
                for k in range(ms.getSize())}

    def inverse_dynamics(self, names, udot):
        a = np.zeros(len(names))
        for n, v in zip(names, udot):
            a[self.u_index[n]] = v
        tau = self.solver.solve(self.state, osim.Vector.createFromMat(a)).to_numpy()
        return np.array([tau[self.u_index[n]] for n in names])


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def random_states(rng, names, cpl, count):
    idx = {n: k for k, n in enumerate(names)}
    for _ in range(count):
        q, u, a = (rng.uniform(-1.0, 1.0, len(names)) for _ in range(3))
        for dep, ind, m, c in cpl:
            q[idx[dep]] = m * q[idx[ind]] + c
            u[idx[dep]] = m * u[idx[ind]]
            a[idx[dep]] = m * a[idx[ind]]
        yield q, u, a


def compare(bindir, urdf, markers, osim_path, states, seed):
    """Worst relative marker and inverse-dynamics differences over the random states."""
    exe = os.path.join(bindir, "rea_dynamics")
    first = json.loads(run([exe, "--urdf", urdf]))
    names = first["coordinates"]
    om = OsimModel(osim_path)
    worst_m = worst_f = worst_c = 0.0
    cpl = couplings(urdf)
    if om.model.getConstraintSet().getSize() != len(cpl):
        raise RuntimeError("%s: %d constraints for %d couplings" %
                           (osim_path, om.model.getConstraintSet().getSize(), len(cpl)))
    rng = np.random.default_rng(seed)
    for q, u, a in random_states(rng, names, cpl, states):
        r = rea_state(exe, urdf, names, q, u, markers)
        tau_rea = np.array(r["mass_matrix"]) @ a + np.array(r["bias"])
        om.set(names, q, u)
        worst_f = max(worst_f, rel(om.inverse_dynamics(names, a), tau_rea))
        worst_c = max(worst_c, om.constraint_error())
        if markers:
            mo = om.markers()
            worst_m = max(worst_m, rel([mo[k] for k in r["markers"]], list(r["markers"].values())))
    # The couplers hold exactly the couplings (zero error above) and only them.
    if cpl:
        q[names.index(cpl[0][0])] += 0.01
        om.set(names, q, u)
        if om.constraint_error() < 1e-3:
            raise RuntimeError("%s: a broken coupling leaves no constraint error" % osim_path)
    return worst_m, max(worst_f, worst_c)


def mutations(text):
    """Exported-model variants that must not pass: every inertia's products dropped (inertial
    frame rotations ignored), every inertia's X and Y moments swapped (an axis swap), the first
    non-trivial child-frame orientation dropped (a joint axis left on OpenSim's Z or X)."""
    out = []

    def every_inertia(f):
        def one(m):
            v = [float(x) for x in m.group(1).split()]
            return "<inertia>" + " ".join(repr(x) for x in f(v)) + "</inertia>"
        return re.sub(r"<inertia>([^<]*)</inertia>", one, text)

    tensors = [[float(x) for x in t.split()] for t in re.findall(r"<inertia>([^<]*)</inertia>", text)]
    if any(max(map(abs, v[3:])) > 1e-9 * max(v[:3]) for v in tensors):  # rotated inertial frames
        out.append(("inertia products dropped", every_inertia(lambda v: v[:3] + [0.0] * 3)))
    out.append(("inertia X and Y swapped", every_inertia(lambda v: [v[1], v[0]] + v[2:])))
    for m in re.finditer(r"_child_offset\">\s*<socket_parent>[^<]*</socket_parent>\s*"
                         r"<translation>[^<]*</translation>\s*<orientation>([^<]*)</orientation>", text):
        if m.group(1) != "0 0 0":
            s, e = m.span(1)
            out.append(("a joint axis left on Z/X", text[:s] + "0 0 0" + text[e:]))
            break
    return out


def check_models(args, tmp):
    failed = False
    for item in args.urdf:
        urdf, _, markers = item.partition("=")
        path = os.path.join(tmp, os.path.basename(urdf) + ".osim")
        cmd = [os.path.join(args.bin, "rea_model"), "--osim", path, "--urdf", urdf]
        run(cmd + (["--markers", markers] if markers else []))
        wm, wf = compare(args.bin, urdf, markers, path, args.states, args.seed)
        ok = wm <= args.tol and wf <= args.tol
        failed |= not ok
        print("%-32s markers %s  inverse dynamics %.2e  %s" %
              (os.path.basename(urdf), "%.2e" % wm if markers else "   -    ", wf,
               "ok" if ok else "FAIL"))
        text = open(path).read()
        for what, mutated in mutations(text):
            bad = os.path.join(tmp, "mutated.osim")
            open(bad, "w").write(mutated)
            bm, bf = compare(args.bin, urdf, markers, bad, 2, args.seed)
            seen = max(bm, bf) > args.tol
            failed |= not seen
            print("    mutation (%s): worst %.2e  %s" % (what, max(bm, bf),
                                                          "detected" if seen else "NOT DETECTED"))
    return failed


def read_sto(path):
    with open(path) as f:
        lines = f.read().splitlines()
    end = next(k for k, l in enumerate(lines) if l.strip() == "endheader")
    labels = lines[end + 1].split("\t")
    data = np.array([[float(x) for x in l.split("\t")] for l in lines[end + 2:] if l.strip()])
    return labels, data


def root_residuals(model_path, loads_path, labels, data):
    """Largest |root generalized force| (3 slides, N) and moment (3 rotations, N m) over the
    frames, OpenSim's inverse dynamics on the states with the loads (None: without them)."""
    om = OsimModel(model_path, loads_path)
    names = [l.split("/")[2] for l in labels if l.endswith("/value")]
    n = len(names)
    worst = np.zeros(2)
    for row in data:
        t, q, u, a = row[0], row[1:1 + n], row[1 + n:1 + 2 * n], row[1 + 2 * n:1 + 3 * n]
        om.set(names, q, u, t)
        tau = om.inverse_dynamics(names, a)
        worst = np.maximum(worst, [np.max(np.abs(tau[:3])), np.max(np.abs(tau[3:6]))])
    return worst, om.model.getTotalMass(om.state) * 9.80665, names[:6]


def joint_moments_against_opensim(model_path, loads_path, labels, data, moments_path):
    """Largest |rea's joint moment − OpenSim's InverseDynamicsSolver| over frames and coordinates,
    relative to the largest |moment| of the frame (at least 1 N m)."""
    om = OsimModel(model_path, loads_path)
    names = [l.split("/")[2] for l in labels if l.endswith("/value")]
    n = len(names)
    mlabels, mdata = read_sto(moments_path)
    column = {}
    for k, l in enumerate(mlabels[1:]):
        for suffix in ("_moment", "_force"):
            if l.endswith(suffix):
                column[l[: -len(suffix)]] = k + 1
    missing = [c for c in names if c not in column]
    if missing:
        return float("inf"), "no column for " + ", ".join(missing)
    worst = 0.0
    for row, mrow in zip(data, mdata):
        t, q, u, a = row[0], row[1:1 + n], row[1 + n:1 + 2 * n], row[1 + 2 * n:1 + 3 * n]
        om.set(names, q, u, t)
        tau = np.asarray(om.inverse_dynamics(names, a))
        ours = np.array([mrow[column[c]] for c in names])
        worst = max(worst, float(np.max(np.abs(tau - ours)) / max(1.0, float(np.max(np.abs(tau))))))
    return worst, "%d frames, %d coordinates" % (len(data), n)


def check_rea(args):
    stem = os.path.join(args.rea, args.name)
    labels, data = read_sto(stem + "_rea_states.sto")
    model = stem + "_calibrated.osim"
    (f, m), weight, root = root_residuals(model, stem + "_grf_external_loads.xml", labels, data)
    ok = f <= args.rea_tol * weight and m <= args.rea_tol * weight
    print("REA result %s (%d frames, root %s): max |root force| %.2e N, |root moment| %.2e N m "
          "(body weight %.1f N)  %s" % (stem, len(data), ",".join(root), f, m, weight,
                                        "ok" if ok else "FAIL"))
    # Without the loads the root must carry the body: shows the ExternalLoads pair was applied.
    (f0, m0), _, _ = root_residuals(model, None, labels, data)
    seen = f0 > 0.5 * weight
    print("    loads left out: max |root force| %.1f N, |root moment| %.1f N m  %s" %
          (f0, m0, "detected" if seen else "NOT DETECTED"))
    # The .osim rea_calibrate wrote against rea_dynamics on the calibrated URDF it wrote.
    wm, wf = compare(args.bin, stem + "_calibrated.urdf", stem + "_calibrated_markers.yaml",
                     model, args.states, args.seed)
    same = wm <= args.tol and wf <= args.tol
    print("    %s: markers %.2e  inverse dynamics %.2e  %s" %
          (os.path.basename(model), wm, wf, "ok" if same else "FAIL"))
    # The joint moments rea_calibrate wrote against OpenSim's inverse dynamics of the same states.
    jm, what = joint_moments_against_opensim(model, stem + "_grf_external_loads.xml", labels, data,
                                             stem + "_joint_moments.sto")
    jm_ok = jm <= args.tol
    print("    joint moments (%s): max relative difference %.2e against OpenSim's InverseDynamicsSolver  %s" %
          (what, jm, "ok" if jm_ok else "FAIL"))
    return not (ok and seen and same and jm_ok)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bin", required=True, help="directory of rea_model and rea_dynamics")
    p.add_argument("--urdf", action="append", default=[], metavar="URDF[=MARKERS.yaml]")
    p.add_argument("--states", type=int, default=10)
    p.add_argument("--tol", type=float, default=1e-9)
    p.add_argument("--seed", type=int, default=20261215)
    p.add_argument("--rea", metavar="DIR", help="an rea_calibrate output directory")
    p.add_argument("--name", default="rea", help="its output name (default rea)")
    p.add_argument("--rea-tol", type=float, default=1e-9,
                   help="root residual bound, relative to body weight (default 1e-9)")
    args = p.parse_args()
    for exe in ("rea_model", "rea_dynamics"):
        if not os.access(os.path.join(args.bin, exe), os.X_OK):
            print("crosscheck_opensim: no %s in %s" % (exe, args.bin), file=sys.stderr)
            return 2
    osim.Logger.setLevelString("warn")
    with tempfile.TemporaryDirectory() as tmp:
        failed = check_models(args, tmp)
    if args.rea:
        failed |= check_rea(args)
    print("crosscheck_opensim: %s" % ("FAILED" if failed else "all checks passed"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
