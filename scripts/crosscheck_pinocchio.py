#!/usr/bin/env python3
"""Cross-check rea_dynamics against Pinocchio.

For every URDF, build the fixed-base Pinocchio model, draw seeded random states and compare
rea's joint-space mass matrix and bias forces (C(q,qd)qd + g(q) = Pinocchio's nonLinearEffects)
with Pinocchio's, under gravity along -Y (the lab convention) and along -Z. Also checks that
rea_dynamics rejects the malformed models in tests/urdf/bad/.

    scripts/crosscheck_pinocchio.py --rea-dynamics build/rea_dynamics            # tests/urdf
    scripts/crosscheck_pinocchio.py --rea-dynamics build/rea_dynamics --example-robots
    scripts/crosscheck_pinocchio.py --self-test      # checks this script with Pinocchio alone

Exit status: 0 when everything passes, 1 when a check fails, 2 on a usage error (for example
rea_dynamics missing). See scripts/CROSSCHECK.md.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

try:
    import pinocchio as pin
except ImportError:  # pragma: no cover - reported to the user
    sys.exit("crosscheck: Pinocchio is not importable; run scripts/install-test-deps.sh")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TEST_URDF_DIR = os.path.join(ROOT, "tests", "urdf")
BAD_URDF_DIR = os.path.join(TEST_URDF_DIR, "bad")
G = 9.81
GRAVITIES = {"-Y": (0.0, -G, 0.0), "-Z": (0.0, 0.0, -G)}
MOVABLE = ("revolute", "continuous", "prismatic")

# example-robot-data models tried by --example-robots (path under .../example-robot-data/robots).
EXAMPLE_ROBOTS = [
    "talos_data/robots/talos_full_v2.urdf",
    "talos_data/robots/talos_reduced.urdf",
    "romeo_description/urdf/romeo.urdf",
    "human_description/robots/human.urdf",
    "simple_humanoid_description/urdf/simple_humanoid.urdf",
    "icub_description/robots/icub_reduced.urdf",
    "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "ur_description/urdf/ur5_robot.urdf",
    "panda_description/urdf/panda.urdf",
    "iiwa_description/urdf/iiwa.urdf",
    "kinova_description/robots/kinova.urdf",
    "xarm_description/urdf/xarm7.urdf",
]


# --------------------------------------------------------------------------------------------
# An independent URDF sanity checker (used to confirm the malformed test models are malformed
# in the way their file names say, and that the good ones are clean).
# --------------------------------------------------------------------------------------------

def urdf_problems(path):
    """Return a list of (code, message) for what is wrong with the URDF at `path`."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return [("not_xml", str(e))]
    if root.tag != "robot":
        return [("not_robot", "root element is <%s>" % root.tag)]
    problems = []
    links = {}
    for link in root.findall("link"):
        links[link.get("name")] = link
    children = set()
    for joint in root.findall("joint"):
        name = joint.get("name")
        jtype = joint.get("type")
        parent = joint.find("parent")
        child = joint.find("child")
        for role, el in (("parent", parent), ("child", child)):
            lname = None if el is None else el.get("link")
            if lname not in links:
                problems.append(("missing_link", "joint %s: %s link %r not defined"
                                 % (name, role, lname)))
        if child is not None:
            children.add(child.get("link"))
        if jtype in ("floating", "planar"):
            problems.append(("floating_joint", "joint %s has type %s" % (name, jtype)))
        elif jtype not in MOVABLE + ("fixed",):
            problems.append(("bad_joint_type", "joint %s has type %r" % (name, jtype)))
        if jtype in MOVABLE:
            axis = joint.find("axis")
            xyz = [1.0, 0.0, 0.0] if axis is None else [float(v) for v in
                                                        axis.get("xyz", "1 0 0").split()]
            if np.linalg.norm(xyz) < 1e-12:
                problems.append(("zero_axis", "joint %s has axis %s" % (name, xyz)))
    roots = [n for n in links if n not in children]
    if len(roots) != 1:
        problems.append(("two_roots", "%d root links: %s" % (len(roots), roots)))
    for lname, link in links.items():
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass = float(inertial.find("mass").get("value"))
        if mass < 0:
            problems.append(("negative_mass", "link %s has mass %g" % (lname, mass)))
        it = inertial.find("inertia")
        if it is None:
            continue
        g = lambda k: float(it.get(k, "0"))
        I = np.array([[g("ixx"), g("ixy"), g("ixz")],
                      [g("ixy"), g("iyy"), g("iyz")],
                      [g("ixz"), g("iyz"), g("izz")]])
        ev = np.linalg.eigvalsh(I)
        if mass > 0 and ev[0] <= 0:
            problems.append(("inertia_not_pd", "link %s inertia eigenvalues %s" % (lname, ev)))
        elif mass > 0 and ev[2] > ev[0] + ev[1] * (1 + 1e-9):
            problems.append(("triangle", "link %s violates the triangle inequality" % lname))
    return problems


# What each malformed test model must be flagged for (keyed by file name).
BAD_EXPECTED = {
    "not_xml.urdf": "not_xml",
    "joint_missing_child_link.urdf": "missing_link",
    "two_roots.urdf": "two_roots",
    "floating_joint.urdf": "floating_joint",
    "revolute_zero_axis.urdf": "zero_axis",
    "negative_mass.urdf": "negative_mass",
    "inertia_not_positive_definite.urdf": "inertia_not_pd",
}


# --------------------------------------------------------------------------------------------
# Pinocchio side
# --------------------------------------------------------------------------------------------

class PinModel:
    """A fixed-base Pinocchio model with rea-style coordinates (one per movable joint; a
    continuous joint's coordinate is its angle)."""

    def __init__(self, urdf):
        self.urdf = urdf
        # mimic=False (the default): mimic joints become independent joints, so the mass
        # matrix is the full one over all movable joints, as rea computes it.
        self.model = pin.buildModelFromUrdf(urdf)
        self.data = self.model.createData()
        self.joints = []  # (name, idx_q, nq, idx_v, kind, lower, upper)
        for jid in range(1, self.model.njoints):
            jm = self.model.joints[jid]
            if jm.nv != 1:
                raise ValueError("joint %s has nv=%d (only 1-DOF joints are comparable)"
                                 % (self.model.names[jid], jm.nv))
            short = jm.shortname()
            kind = ("continuous" if jm.nq == 2 else
                    "prismatic" if short.startswith("JointModelP") else "revolute")
            lo = hi = None
            if jm.nq == 1:
                lo = float(self.model.lowerPositionLimit[jm.idx_q])
                hi = float(self.model.upperPositionLimit[jm.idx_q])
            self.joints.append((self.model.names[jid], jm.idx_q, jm.nq, jm.idx_v, kind, lo, hi))
        self.joints.sort(key=lambda j: j[3])
        self.coordinates = [j[0] for j in self.joints]
        self.n = self.model.nv

    def pin_q(self, angles):
        q = np.zeros(self.model.nq)
        for (_, iq, nq, iv, _, _, _), a in zip(self.joints, angles):
            if nq == 1:
                q[iq] = a
            else:
                q[iq], q[iq + 1] = math.cos(a), math.sin(a)
        return q

    def sample(self, rng):
        """q within the joint limits (clipped to +-pi rad / +-1 m), or +-1 where there are none;
        qd ~ N(0, 1)."""
        q = np.empty(self.n)
        for k, (_, _, _, _, kind, lo, hi) in enumerate(self.joints):
            span = 1.0 if kind == "prismatic" else math.pi
            if lo is None or not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
                a, b = -1.0, 1.0
                if lo is not None and math.isfinite(lo) and hi == lo:
                    a = b = lo
            else:
                a, b = max(lo, -span), min(hi, span)
                if b <= a:
                    a, b = lo, min(hi, lo + 1.0)
            q[k] = rng.uniform(a, b)
        return q, rng.standard_normal(self.n)

    def dynamics(self, angles, rates, gravity):
        self.model.gravity.linear = np.array(gravity, dtype=float)
        q = self.pin_q(angles)
        M = pin.crba(self.model, self.data, q).copy()
        M = np.triu(M) + np.triu(M, 1).T
        b = pin.nonLinearEffects(self.model, self.data, q, np.asarray(rates, float)).copy()
        return M, b


def rel_err(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        return float("inf")
    if a.size == 0:
        return 0.0
    d = np.max(np.abs(a - b))
    return float(d / max(1.0, np.max(np.abs(b)))) if np.isfinite(d) else float("inf")


# --------------------------------------------------------------------------------------------
# rea_dynamics side
# --------------------------------------------------------------------------------------------

class ReaError(Exception):
    pass


def fmt(v):
    return ",".join(repr(float(x)) for x in v)


def run_rea(exe, urdf, gravity, q, qd, coordinates, extra=(), timeout=120):
    cmd = [exe, "--urdf", urdf, "--gravity=" + fmt(gravity), "--q=" + fmt(q),
           "--qd=" + fmt(qd), "--coordinates=" + ",".join(coordinates)] + list(extra)
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise ReaError("timed out after %ds" % timeout)
    if p.returncode != 0:
        raise ReaError("exit %d: %s" % (p.returncode, p.stderr.strip()[-400:]))
    try:
        out = json.loads(p.stdout)
    except ValueError as e:
        raise ReaError("output is not JSON (%s): %r" % (e, p.stdout[:200]))
    return out


def rea_dynamics_fn(exe, urdf, coordinates):
    """A dynamics(angles, rates, gravity) -> (M, b) backed by rea_dynamics, in the order of
    `coordinates` whatever order rea reports."""
    def dyn(angles, rates, gravity):
        out = run_rea(exe, urdf, gravity, angles, rates, coordinates)
        names = out.get("coordinates")
        if sorted(names or []) != sorted(coordinates):
            missing = sorted(set(coordinates) - set(names or []))
            extra = sorted(set(names or []) - set(coordinates))
            raise ReaError("coordinates differ from Pinocchio's: missing %s, extra %s"
                           % (missing, extra))
        perm = [names.index(c) for c in coordinates]
        n = len(names)
        M = np.asarray(out["mass_matrix"], float).reshape(n, n) if n == 0 else \
            np.asarray(out["mass_matrix"], float)
        b = np.asarray(out["bias"], float)
        if M.shape != (n, n) or b.shape != (n,):
            raise ReaError("mass_matrix %s / bias %s do not match %d coordinates"
                           % (M.shape, b.shape, n))
        return M[np.ix_(perm, perm)], b[perm]
    return dyn


# --------------------------------------------------------------------------------------------
# Lagrangian consistency (independent of how M and b were computed)
# --------------------------------------------------------------------------------------------

def lagrange_residuals(dyn, n, q, qd, gravity, h=1e-6):
    """Check bias against M by finite differences of M:
        b(q,qd) - b(q,0) = Mdot qd - 1/2 d/dq (qd' M qd),   Mdot = sum_j dM/dq_j qd_j
    and that g(q) = b(q,0) has a symmetric Jacobian (it is a gradient of the potential).
    Returns (coriolis residual, gravity-jacobian asymmetry), both relative."""
    M0, b = dyn(q, qd, gravity)
    _, g0 = dyn(q, np.zeros(n), gravity)
    dM = []
    dg = []
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        Mp, gp = dyn(q + e, np.zeros(n), gravity)
        Mm, gm = dyn(q - e, np.zeros(n), gravity)
        dM.append((Mp - Mm) / (2 * h))
        dg.append((gp - gm) / (2 * h))
    Mdot = sum(dM[j] * qd[j] for j in range(n))
    grad_ke = np.array([0.5 * qd @ dM[i] @ qd for i in range(n)])
    c_fd = Mdot @ qd - grad_ke
    J = np.array(dg).T  # J[i, j] = d g_i / d q_j
    return rel_err(b - g0, c_fd), rel_err(J, J.T)


# --------------------------------------------------------------------------------------------
# The comparison
# --------------------------------------------------------------------------------------------

def model_has(urdf, what):
    try:
        root = ET.parse(urdf).getroot()
    except ET.ParseError:
        return False
    if what == "mimic":
        return root.find(".//mimic") is not None
    return any(j.get("type") == what for j in root.findall("joint"))


def crosscheck_model(exe, urdf, states, tol, seed, lagrange):
    """Returns a result row dict."""
    row = {"model": os.path.basename(urdf), "dof": "-", "err_M": float("nan"),
           "err_b": float("nan"), "ok": False, "note": ""}
    try:
        pm = PinModel(urdf)
    except Exception as e:  # noqa: BLE001 - report any load failure
        row["note"] = "Pinocchio cannot load: %s" % e
        row["skip"] = True
        return row
    row["dof"] = pm.n
    rng = np.random.default_rng(seed)
    dyn = rea_dynamics_fn(exe, urdf, pm.coordinates)
    emax_M = emax_b = 0.0
    try:
        for k in range(states):
            q, qd = pm.sample(rng)
            if k == 0:
                qd = np.zeros(pm.n)  # one pure-gravity state
            for gname, g in GRAVITIES.items():
                Mr, br = dyn(q, qd, g)
                Mp, bp = pm.dynamics(q, qd, g)
                eM, eb = rel_err(Mr, Mp), rel_err(br, bp)
                emax_M, emax_b = max(emax_M, eM), max(emax_b, eb)
        row["err_M"], row["err_b"] = emax_M, emax_b
        row["ok"] = emax_M <= tol and emax_b <= tol
        if lagrange:
            q, qd = pm.sample(rng)
            rc, rg = lagrange_residuals(dyn, pm.n, q, qd, GRAVITIES["-Y"])
            row["note"] = "lagrange: coriolis %.1e, dg/dq asym %.1e" % (rc, rg)
            if not (rc < 1e-5 and rg < 1e-5):
                row["ok"] = False
    except ReaError as e:
        row["note"] = "rea_dynamics: %s" % e
        row["ok"] = False
    if model_has(urdf, "mimic"):
        row["note"] = (row["note"] + "; " if row["note"] else "") + "mimic joints taken as independent"
    return row


def check_bad_model(exe, urdf):
    """rea_dynamics must refuse a malformed URDF with a non-zero exit (not a crash)."""
    row = {"model": "bad/" + os.path.basename(urdf), "dof": "-", "err_M": float("nan"),
           "err_b": float("nan"), "ok": False, "note": ""}
    cmd = [exe, "--urdf", urdf, "--gravity=0,-9.81,0", "--q=0", "--qd=0"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        row["note"] = "timed out"
        return row
    msg = (p.stderr.strip().splitlines() or [""])[-1]
    msg = msg.replace(urdf + ": ", "").replace(exe + ": ", "")[:90]
    if p.returncode > 0:
        row["ok"] = True
        row["note"] = "rejected (exit %d): %s" % (p.returncode, msg)
    elif p.returncode < 0:
        row["note"] = "CRASHED (signal %d)" % -p.returncode
    else:
        row["note"] = "ACCEPTED a malformed model"
    return row


def print_table(rows, tol, out=sys.stdout):
    w = max([len("model")] + [len(r["model"]) for r in rows])
    out.write("%-*s %5s %12s %12s  %s\n" % (w, "model", "DOF", "max rel M", "max rel bias",
                                            "result"))
    for r in rows:
        res = "skip" if r.get("skip") else ("PASS" if r["ok"] else "FAIL")
        em = "-" if math.isnan(r["err_M"]) else "%.2e" % r["err_M"]
        eb = "-" if math.isnan(r["err_b"]) else "%.2e" % r["err_b"]
        out.write("%-*s %5s %12s %12s  %s%s\n" % (w, r["model"], r["dof"], em, eb, res,
                                                  ("  " + r["note"]) if r["note"] else ""))
    out.write("tolerance %.1e (relative: max|A-B| / max(1, max|B|)); gravity -Y and -Z\n" % tol)


def example_robots_dir():
    try:
        import importlib.metadata as md
        d = md.distribution("example-robot-data").locate_file(
            "cmeel.prefix/share/example-robot-data/robots")
        d = str(d)
        return d if os.path.isdir(d) else None
    except Exception:  # noqa: BLE001
        return None


def example_robot_urdfs(log):
    base = example_robots_dir()
    if base is None:
        log("example-robot-data is not installed (scripts/install-test-deps.sh); skipped")
        return []
    urdfs = []
    for rel in EXAMPLE_ROBOTS:
        path = os.path.join(base, rel)
        if not os.path.isfile(path):
            log("example robot %s: not in this example-robot-data; skipped" % rel)
            continue
        if model_has(path, "floating") or model_has(path, "planar"):
            log("example robot %s: has a floating/planar joint (rea is fixed-base); skipped" % rel)
            continue
        urdfs.append(path)
    return urdfs


def test_urdfs():
    return sorted(os.path.join(TEST_URDF_DIR, f) for f in os.listdir(TEST_URDF_DIR)
                  if f.endswith(".urdf"))


def bad_urdfs():
    return sorted(os.path.join(BAD_URDF_DIR, f) for f in os.listdir(BAD_URDF_DIR)
                  if f.endswith(".urdf"))


def run_crosscheck(args, log):
    exe = args.rea_dynamics
    if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
        if not os.path.isabs(exe) and os.sep not in exe:
            from shutil import which
            exe = which(exe) or exe
    if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
        sys.stderr.write("crosscheck: rea_dynamics not found or not executable at %r "
                         "(build it first: cmake --build build)\n" % args.rea_dynamics)
        return 2
    urdfs = list(args.urdf or [])
    use_defaults = not urdfs and not args.example_robots
    if use_defaults or args.test_models:
        urdfs += test_urdfs()
    if args.example_robots:
        ex = example_robot_urdfs(log)
        log("example robots run: %s" % ", ".join(os.path.basename(u) for u in ex))
        urdfs += ex
    rows = []
    for i, u in enumerate(urdfs):
        lagrange = args.lagrange and (u.startswith(TEST_URDF_DIR) or args.lagrange_all)
        rows.append(crosscheck_model(exe, u, args.states, args.tol, args.seed + i, lagrange))
    if (use_defaults or args.test_models) and not args.no_bad:
        rows += [check_bad_model(exe, u) for u in bad_urdfs()]
    print_table(rows, args.tol)
    failed = [r for r in rows if not r["ok"] and not r.get("skip")]
    print("%d passed, %d failed, %d skipped" % (
        sum(1 for r in rows if r["ok"]), len(failed), sum(1 for r in rows if r.get("skip"))))
    return 1 if failed else 0


# --------------------------------------------------------------------------------------------
# rea_dynamics emulator (Pinocchio behind rea's command line) and self-test
# --------------------------------------------------------------------------------------------

def emulate_rea_dynamics(argv):
    """Behaves like rea_dynamics (see scripts/CROSSCHECK.md), computed with Pinocchio. Its
    default coordinate order is the reverse of Pinocchio's, so the cross-check's handling of
    --coordinates is exercised. CROSSCHECK_EMULATE_PERTURB=x adds x to M[0][0] and bias[0]."""
    p = argparse.ArgumentParser(prog="rea_dynamics (emulated)")
    p.add_argument("--urdf", required=True)
    p.add_argument("--gravity", default="0,-9.81,0")
    p.add_argument("--q", default="")
    p.add_argument("--qd", default="")
    p.add_argument("--coordinates", default=None)
    p.add_argument("--bench", type=int, default=0)
    a = p.parse_args(argv)
    vec = lambda s: [float(x) for x in s.split(",") if x.strip()] if s else []
    problems = urdf_problems(a.urdf)
    if problems:
        sys.stderr.write("rea_dynamics (emulated): %s\n" % problems[0][1])
        return 1
    pm = PinModel(a.urdf)
    order = [c for c in a.coordinates.split(",") if c] if a.coordinates else pm.coordinates[::-1]
    if sorted(order) != sorted(pm.coordinates):
        sys.stderr.write("rea_dynamics (emulated): --coordinates must name every movable joint\n")
        return 1
    q, qd, g = vec(a.q), vec(a.qd), vec(a.gravity)
    if len(q) != pm.n or len(qd) != pm.n or len(g) != 3:
        sys.stderr.write("rea_dynamics (emulated): expected %d values for --q and --qd\n" % pm.n)
        return 1
    perm = [order.index(c) for c in pm.coordinates]  # pinocchio k -> position in `order`
    qp = np.array([q[perm[k]] for k in range(pm.n)])
    qdp = np.array([qd[perm[k]] for k in range(pm.n)])
    M, b = pm.dynamics(qp, qdp, g)
    inv = [pm.coordinates.index(c) for c in order]
    M, b = M[np.ix_(inv, inv)], b[inv]
    d = float(os.environ.get("CROSSCHECK_EMULATE_PERTURB", "0"))
    M[0, 0] += d
    b[0] += d
    json.dump({"coordinates": order, "mass_matrix": M.tolist(), "bias": b.tolist(),
               "crba_us": 0.0, "bias_us": 0.0}, sys.stdout)
    sys.stdout.write("\n")
    return 0


def self_test(args, log):
    """Checks this script and the test models with Pinocchio alone."""
    failures = []

    def check(cond, what):
        log(("ok    " if cond else "FAIL  ") + what)
        if not cond:
            failures.append(what)

    # 1. The test models: good ones are clean and load in Pinocchio; bad ones are malformed
    #    in the way their names say.
    for u in test_urdfs():
        probs = urdf_problems(u)
        check(not probs, "%s is well-formed %s" % (os.path.basename(u), probs or ""))
        try:
            pm = PinModel(u)
            check(True, "%s loads in Pinocchio (%d DOF)" % (os.path.basename(u), pm.n))
        except Exception as e:  # noqa: BLE001
            check(False, "%s loads in Pinocchio: %s" % (os.path.basename(u), e))
    names = set(os.path.basename(u) for u in bad_urdfs())
    check(names == set(BAD_EXPECTED), "bad/ holds exactly %s" % sorted(BAD_EXPECTED))
    for u in bad_urdfs():
        base = os.path.basename(u)
        codes = [c for c, _ in urdf_problems(u)]
        want = BAD_EXPECTED.get(base)
        check(codes == [want], "bad/%s is malformed only as named (%s): found %s"
              % (base, want, codes))
        try:
            pin.buildModelFromUrdf(u)
            log("      (Pinocchio accepts bad/%s)" % base)
        except Exception as e:  # noqa: BLE001
            log("      (Pinocchio rejects bad/%s: %s)" % (base, str(e).splitlines()[0][:70]))

    # 2. Pinocchio against itself, and Lagrangian consistency of its M and bias.
    rng = np.random.default_rng(args.seed)
    for u in test_urdfs():
        pm = PinModel(u)
        base = os.path.basename(u)
        worst = {"rnea-M": 0.0, "rnea-b": 0.0, "KE": 0.0, "PE": 0.0, "sym": 0.0}
        min_eig = float("inf")
        for _ in range(args.states):
            q, qd = pm.sample(rng)
            g = GRAVITIES["-Y"]
            M, b = pm.dynamics(q, qd, g)
            Mraw = pin.crba(pm.model, pm.data, pm.pin_q(q))
            worst["sym"] = max(worst["sym"], rel_err(np.triu(Mraw), np.triu(M)))
            min_eig = min(min_eig, np.linalg.eigvalsh(M)[0])
            qp = pm.pin_q(q)
            z = np.zeros(pm.n)
            gq = pin.rnea(pm.model, pm.data, qp, z, z).copy()
            Mr = np.column_stack([pin.rnea(pm.model, pm.data, qp, z, np.eye(pm.n)[k]) - gq
                                  for k in range(pm.n)])
            worst["rnea-M"] = max(worst["rnea-M"], rel_err(Mr, M))
            worst["rnea-b"] = max(worst["rnea-b"], rel_err(pin.rnea(pm.model, pm.data, qp, qd, z), b))
            ke = pin.computeKineticEnergy(pm.model, pm.data, qp, qd)
            worst["KE"] = max(worst["KE"], rel_err(0.5 * qd @ M @ qd, ke))
            # g = dV/dq by central differences in rea's coordinates.
            h = 1e-6
            gfd = np.array([(pin.computePotentialEnergy(pm.model, pm.data, pm.pin_q(q + h * e))
                             - pin.computePotentialEnergy(pm.model, pm.data, pm.pin_q(q - h * e)))
                            / (2 * h) for e in np.eye(pm.n)])
            worst["PE"] = max(worst["PE"], rel_err(gfd, gq))
        check(worst["rnea-M"] < 1e-12 and worst["rnea-b"] < 1e-12 and worst["sym"] == 0.0,
              "%s: crba == RNEA columns (%.1e), nonLinearEffects == rnea(q,qd,0) (%.1e)"
              % (base, worst["rnea-M"], worst["rnea-b"]))
        check(worst["KE"] < 1e-12, "%s: qd'M qd/2 == kinetic energy (%.1e)" % (base, worst["KE"]))
        check(worst["PE"] < 1e-6, "%s: g(q) == dV/dq by finite differences (%.1e)"
              % (base, worst["PE"]))
        check(min_eig > 0, "%s: M positive definite (min eigenvalue %.2e)" % (base, min_eig))
        q, qd = pm.sample(rng)
        rc, rg = lagrange_residuals(pm.dynamics, pm.n, q, qd, GRAVITIES["-Z"])
        check(rc < 1e-6 and rg < 1e-6, "%s: C(q,qd)qd == Mdot qd - d(qd'M qd/2)/dq (%.1e), "
              "dg/dq symmetric (%.1e)" % (base, rc, rg))

    # 3. End to end against the emulator: must pass, and a perturbed emulator must fail.
    me = os.path.abspath(__file__)
    emu = os.path.join(os.environ.get("TMPDIR", "/tmp"), "crosscheck-emulated-rea-%d" % os.getpid())
    with open(emu, "w") as f:
        f.write("#!/bin/sh\nexec %s %s --emulate-rea-dynamics \"$@\"\n" % (sys.executable, me))
    os.chmod(emu, 0o755)
    try:
        base_cmd = [sys.executable, me, "--rea-dynamics", emu, "--states", "2", "--lagrange"]
        p = subprocess.run(base_cmd, capture_output=True, text=True)
        sys.stdout.write(p.stdout)
        check(p.returncode == 0, "cross-check against emulated rea_dynamics passes")
        env = dict(os.environ, CROSSCHECK_EMULATE_PERTURB="1e-7")
        p = subprocess.run(base_cmd[:-1] + ["--states", "1", "--no-bad"], capture_output=True,
                           text=True, env=env)
        check(p.returncode == 1 and "FAIL" in p.stdout,
              "a 1e-7 error in the emulator's M[0][0] and bias[0] is caught")
        p = subprocess.run([sys.executable, me, "--rea-dynamics", emu + ".missing"],
                           capture_output=True, text=True)
        check(p.returncode == 2 and "not found" in p.stderr,
              "a missing rea_dynamics is reported (exit 2)")
    finally:
        os.unlink(emu)
    print("self-test: %d checks failed:\n  %s" % (len(failures), "\n  ".join(failures))
          if failures else "self-test: all checks passed")
    return 1 if failures else 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--emulate-rea-dynamics"]:
        return emulate_rea_dynamics(argv[1:])
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--rea-dynamics", metavar="PATH", help="the rea_dynamics executable")
    p.add_argument("--urdf", action="append", metavar="FILE",
                   help="a URDF to check (repeatable; default: tests/urdf/*.urdf)")
    p.add_argument("--test-models", action="store_true",
                   help="also check tests/urdf (implied when neither --urdf nor --example-robots)")
    p.add_argument("--example-robots", action="store_true",
                   help="add humanoid and arm models from example-robot-data")
    p.add_argument("--states", type=int, default=10, help="random states per model (default 10)")
    p.add_argument("--tol", type=float, default=1e-9, help="relative tolerance (default 1e-9)")
    p.add_argument("--seed", type=int, default=20240611)
    p.add_argument("--lagrange", action="store_true",
                   help="also check rea's bias against finite differences of rea's M "
                        "(tests/urdf models only; 2n+2 extra calls per model)")
    p.add_argument("--lagrange-all", action="store_true", help="--lagrange on every model")
    p.add_argument("--no-bad", action="store_true", help="skip the tests/urdf/bad models")
    p.add_argument("--self-test", action="store_true",
                   help="check this script and the test models with Pinocchio alone")
    args = p.parse_args(argv)
    log = lambda m: sys.stderr.write(m + "\n")
    if args.self_test:
        return self_test(args, lambda m: sys.stdout.write(m + "\n"))
    if not args.rea_dynamics:
        p.error("--rea-dynamics PATH is required (or --self-test)")
    return run_crosscheck(args, log)


if __name__ == "__main__":
    sys.exit(main())
