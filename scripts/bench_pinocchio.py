#!/usr/bin/env python3
"""Time Pinocchio's mass matrix (crba) and bias forces (nonLinearEffects) from Python.

    scripts/bench_pinocchio.py --urdf FILE [--calls N] [--repeats R] [--rea-dynamics PATH]

The model is fixed-base (pinocchio.buildModelFromUrdf, mimic joints as independent joints),
evaluated at one seeded random state. Each figure is the median over R batches of the time of
a batch of N calls divided by N, measured with time.perf_counter_ns. These are Python-side
timings: each includes the cost of one Python -> C++ call (argument conversion, returning a
numpy view). To estimate that cost the script also times an empty Python loop and a loop
calling trivial Pinocchio functions. With --rea-dynamics, rea's own in-process figures
(`--bench N`: crba_us, bias_us) for the same state are added. Prints JSON.
"""

import argparse
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time

import numpy as np

try:
    import pinocchio as pin
except ImportError:
    sys.exit("bench_pinocchio: Pinocchio is not importable; run scripts/install-test-deps.sh")


def per_call_us(fn, calls, repeats):
    """Median over `repeats` batches of (batch time / calls), in microseconds, plus the spread."""
    fn()  # warm up (first-call allocations)
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        for _ in range(calls):
            fn()
        samples.append((time.perf_counter_ns() - t0) / calls / 1e3)
    return {"median_us": statistics.median(samples), "min_us": min(samples),
            "max_us": max(samples)}


def per_call_us_loop(loop, calls, repeats):
    """Same, for a function `loop(calls)` that runs its own loop of `calls` iterations."""
    loop(calls)
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        loop(calls)
        samples.append((time.perf_counter_ns() - t0) / calls / 1e3)
    return {"median_us": statistics.median(samples), "min_us": min(samples),
            "max_us": max(samples)}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--urdf", required=True)
    p.add_argument("--calls", type=int, default=20000, help="calls per batch (default 20000)")
    p.add_argument("--repeats", type=int, default=15, help="batches (default 15)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--gravity", default="0,-9.81,0")
    p.add_argument("--rea-dynamics", metavar="PATH",
                   help="also run `rea_dynamics --bench CALLS` on the same state")
    a = p.parse_args()

    model = pin.buildModelFromUrdf(a.urdf)
    model.gravity.linear = np.array([float(x) for x in a.gravity.split(",")])
    data = model.createData()
    rng = np.random.default_rng(a.seed)
    # Angles in +-1 rad (or within the limits when tighter); continuous joints as (cos, sin).
    q = np.zeros(model.nq)
    angles = []
    names = []
    for jid in range(1, model.njoints):
        jm = model.joints[jid]
        lo = max(-1.0, model.lowerPositionLimit[jm.idx_q]) if jm.nq == 1 else -1.0
        hi = min(1.0, model.upperPositionLimit[jm.idx_q]) if jm.nq == 1 else 1.0
        x = rng.uniform(lo, hi) if hi > lo else lo
        angles.append(x)
        names.append(model.names[jid])
        if jm.nq == 1:
            q[jm.idx_q] = x
        else:
            q[jm.idx_q], q[jm.idx_q + 1] = math.cos(x), math.sin(x)
    v = rng.standard_normal(model.nv)
    N, R = a.calls, a.repeats

    crba = lambda: pin.crba(model, data, q)
    nle = lambda: pin.nonLinearEffects(model, data, q, v)

    def both():
        pin.crba(model, data, q)
        pin.nonLinearEffects(model, data, q, v)

    def empty_loop(n):
        for _ in range(n):
            pass

    def lambda_loop(n):  # the loop plus one Python-level call, as each timed batch pays
        f = lambda: None
        for _ in range(n):
            f()

    out = {
        "urdf": os.path.abspath(a.urdf),
        "nq": model.nq, "nv": model.nv, "njoints": model.njoints - 1,
        "calls_per_batch": N, "batches": R,
        "pinocchio_version": pin.__version__,
        "python": platform.python_version(), "machine": platform.processor() or platform.machine(),
        "crba": per_call_us(crba, N, R),
        "nonLinearEffects": per_call_us(nle, N, R),
        "crba_plus_nonLinearEffects": per_call_us(both, N, R),
        "overhead": {
            "empty_python_loop": per_call_us_loop(empty_loop, N, R),
            "python_lambda_call": per_call_us_loop(lambda_loop, N, R),
            "pinocchio_neutral": per_call_us(lambda: pin.neutral(model), N, R),
            "pinocchio_nq_attribute": per_call_us(lambda: model.nq, N, R),
        },
    }
    # The cheapest Pinocchio call that still converts a Model and returns a vector.
    ov = out["overhead"]["pinocchio_neutral"]["median_us"]
    out["estimate_cpp_us"] = {
        "note": "Python figure minus the pinocchio.neutral call cost; rough (neutral does a "
                "little work of its own, and crba returns a view with no copy)",
        "crba": max(0.0, out["crba"]["median_us"] - ov),
        "nonLinearEffects": max(0.0, out["nonLinearEffects"]["median_us"] - ov),
    }
    if a.rea_dynamics:
        cmd = [a.rea_dynamics, "--urdf", a.urdf, "--gravity=" + a.gravity,
               "--q=" + ",".join(repr(float(x)) for x in angles),
               "--qd=" + ",".join(repr(float(x)) for x in v),
               "--coordinates=" + ",".join(names), "--bench", str(N)]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            out["rea_dynamics"] = {"error": "exit %d: %s" % (r.returncode, r.stderr.strip()[-300:])}
        else:
            res = json.loads(r.stdout)
            out["rea_dynamics"] = {k: res.get(k) for k in ("crba_us", "bias_us")}
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
