#!/usr/bin/env python3
"""Time Pinocchio's mass matrix (crba) and bias forces (nonLinearEffects) from Python.

    scripts/bench_pinocchio.py --urdf FILE [--calls N] [--repeats R] [--rea-dynamics PATH]

The model is fixed-base (pinocchio.buildModelFromUrdf, mimic joints as independent joints),
evaluated at one seeded random state. Each figure is the median over R batches of the time of
a batch of N calls divided by N, measured with time.perf_counter_ns. These are Python-side
timings: each includes the cost of one Python -> C++ call (argument conversion, returning a
numpy view). To estimate that cost the script also times an empty Python loop and a loop
calling trivial Pinocchio functions. With --cpp, the same calls are also timed from C++: a
small program is compiled (g++, about 2 minutes the first time, then cached) against the
headers and libraries that the pip wheel ships, and run on the same state. With
--rea-dynamics, rea's own in-process figures (`--bench N`: crba_us, bias_us) for the same
state are added. Prints JSON.
"""

import hashlib
import shutil
import tempfile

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


CPP_SOURCE = r"""
// Times pinocchio::crba and pinocchio::nonLinearEffects from C++ (bench_pinocchio.py --cpp).
// argv: urdf calls repeats q_1..q_nq v_1..v_nv gx gy gz
#include <pinocchio/parsers/urdf.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

template <class F> static double median_us(F f, int calls, int repeats) {
  f();
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f();
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / calls);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

int main(int argc, char** argv) {
  pinocchio::Model m;
  pinocchio::urdf::buildModel(argv[1], m);
  pinocchio::Data d(m);
  int calls = std::atoi(argv[2]), repeats = std::atoi(argv[3]);
  if (argc != 4 + m.nq + m.nv + 3) { std::fprintf(stderr, "bad argument count\n"); return 2; }
  Eigen::VectorXd q(m.nq), v(m.nv);
  int k = 4;
  for (int i = 0; i < m.nq; ++i) q[i] = std::atof(argv[k++]);
  for (int i = 0; i < m.nv; ++i) v[i] = std::atof(argv[k++]);
  for (int i = 0; i < 3; ++i) m.gravity.linear()[i] = std::atof(argv[k++]);
  double tc = median_us([&] { pinocchio::crba(m, d, q); }, calls, repeats);
  double tn = median_us([&] { pinocchio::nonLinearEffects(m, d, q, v); }, calls, repeats);
  double tb = median_us([&] { pinocchio::crba(m, d, q); pinocchio::nonLinearEffects(m, d, q, v); },
                        calls, repeats);
  std::printf("{\"crba_us\": %.4f, \"nonLinearEffects_us\": %.4f, \"both_us\": %.4f}\n", tc, tn, tb);
  return 0;
}
"""


def cpp_bench_binary():
    """Compile (once, cached) the C++ timing program against the pip wheel of Pinocchio."""
    import importlib.metadata as md
    prefix = str(md.distribution("pin").locate_file("cmeel.prefix"))
    eigen = next((d for d in ("/usr/include/eigen3", os.path.join(prefix, "include", "eigen3"))
                  if os.path.isdir(os.path.join(d, "Eigen"))), None)
    cxx = shutil.which("g++") or shutil.which("c++")
    if not (os.path.isdir(os.path.join(prefix, "include", "pinocchio")) and eigen and cxx):
        raise RuntimeError("needs g++, Eigen headers (libeigen3-dev) and the pin wheel's headers")
    flags = ["-O3", "-DNDEBUG", "-std=c++17", "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION",
             "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
             "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
             "-DPINOCCHIO_WITH_URDFDOM", "-I" + os.path.join(prefix, "include"), "-I" + eigen]
    key = hashlib.sha1((CPP_SOURCE + pin.__version__ + prefix + " ".join(flags)).encode())
    cache = os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")),
                         "rea-bench-pinocchio")
    exe = os.path.join(cache, "bench_pinocchio_cpp-" + key.hexdigest()[:12])
    if os.path.exists(exe):
        return exe
    os.makedirs(cache, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "bench.cpp")
        with open(src, "w") as f:
            f.write(CPP_SOURCE)
        lib = os.path.join(prefix, "lib")
        # No -march=native: Eigen's alignment must match the prebuilt libpinocchio.
        cmd = [cxx] + flags + [src, "-o", exe + ".tmp", "-L" + lib, "-lpinocchio_parsers",
                                "-lpinocchio_default", "-Wl,-rpath," + lib]
        sys.stderr.write("bench_pinocchio: compiling the C++ timing program (once)...\n")
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("compiling failed: " + r.stderr[-600:])
        os.replace(exe + ".tmp", exe)
    return exe


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--urdf", required=True)
    p.add_argument("--calls", type=int, default=20000, help="calls per batch (default 20000)")
    p.add_argument("--repeats", type=int, default=15, help="batches (default 15)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--gravity", default="0,-9.81,0")
    p.add_argument("--cpp", action="store_true",
                   help="also time the same calls from C++ (compiles a small program once)")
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
        "note": "Python figure minus the pinocchio.neutral call cost: an upper bound on the "
                "C++ time (the Python crba also fills M's lower triangle); --cpp measures it",
        "crba": max(0.0, out["crba"]["median_us"] - ov),
        "nonLinearEffects": max(0.0, out["nonLinearEffects"]["median_us"] - ov),
    }
    if a.cpp:
        try:
            exe = cpp_bench_binary()
            g = [float(x) for x in a.gravity.split(",")]
            r = subprocess.run([exe, a.urdf, str(N), str(R)] + [repr(float(x)) for x in q]
                               + [repr(float(x)) for x in v] + [repr(x) for x in g],
                               capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError("exit %d: %s" % (r.returncode, r.stderr.strip()[-300:]))
            out["cpp"] = json.loads(r.stdout)
            out["python_call_overhead_us"] = {
                "crba": out["crba"]["median_us"] - out["cpp"]["crba_us"],
                "nonLinearEffects": (out["nonLinearEffects"]["median_us"]
                                     - out["cpp"]["nonLinearEffects_us"]),
            }
        except Exception as e:  # noqa: BLE001 - reported in the JSON
            out["cpp"] = {"error": str(e)}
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
