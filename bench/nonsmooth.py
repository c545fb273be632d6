#!/usr/bin/env python3
"""bench/nonsmooth.py -- the nonsmooth limit against the smooth model, side by side.

    nice -n 5 .venv/bin/python bench/nonsmooth.py [build/src/cli/stickslip] [--no-fig5]

In one run, through the command line (each run a child process; CPU = the child's
user + system time, wall = its elapsed time):

1. The section at V0 = 0.015 (the 150 points after 1000 crossings, 1150 in all):
   - the limit (`--model nonsmooth`, nonsmooth-dopri5) at rtol 1e-9 (section's and
     bifurcation's default tolerances) and 1e-10;
   - the smooth model's fastest method at the paper's eps = 1e-4, dopri5-exp rtol 1e-9
     (section's default; docs/integrators.md), and the same as eps shrinks to 1e-5
     and 1e-6; the explicit dopri5 at eps = 1e-4 and 1e-5 (its steps follow the
     sticking eigenvalue -mu0 N / eps);
   each with its section accuracy against a reference of the same model and method
   at a 100x tighter rtol (and atol), point by point, max over the 8 components.
2. Fig. 5 at the paper's scale (400 values of V0 in [0.001, 0.05], 150 points after
   1000 each, 2 threads) with the limit and with the smooth model's default
   (dopri5-exp rtol 1e-9): wall and CPU, their ratio.

Prints a table; the numbers quoted in docs/nonsmooth.md come from it.  Issue 18's
goal (Fig. 5 of the limit under 30 s wall at a section accuracy of 1e-9, the
tolerance chosen by measurement) is bench/nonsmooth_fig5.py's.
"""
import os
import resource
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(exe, args, out):
    c0, w0 = child_cpu(), time.perf_counter()
    r = subprocess.run([exe, *args, "-q", "-o", out], capture_output=True, text=True)
    wall, cpu = time.perf_counter() - w0, child_cpu() - c0
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return wall, cpu


def section(exe, tmp, name, args, rtol):
    out = os.path.join(tmp, name + ".h5")
    wall, cpu = run(exe, ["section", *args, "--rtol", str(rtol), "--atol", str(rtol / 100)],
                    out)
    with h5py.File(out, "r") as f:
        return f["section/y"][:], wall, cpu


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    exe = args[0] if args else os.path.join(ROOT, "build/src/cli/stickslip")
    fig5 = "--no-fig5" not in sys.argv
    cases = [
        ("limit", ["--model", "nonsmooth"], 1e-9),
        ("limit", ["--model", "nonsmooth"], 1e-10),
        ("eps 1e-4 dopri5-exp", ["--eps", "1e-4", "--method", "dopri5-exp"], 1e-9),
        ("eps 1e-5 dopri5-exp", ["--eps", "1e-5", "--method", "dopri5-exp"], 1e-9),
        ("eps 1e-6 dopri5-exp", ["--eps", "1e-6", "--method", "dopri5-exp"], 1e-9),
        ("eps 1e-4 dopri5", ["--eps", "1e-4", "--method", "dopri5"], 1e-9),
        ("eps 1e-5 dopri5", ["--eps", "1e-5", "--method", "dopri5"], 1e-9),
    ]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        base_cpu = None
        for i, (name, a, rtol) in enumerate(cases):
            y, wall, cpu = section(exe, tmp, f"c{i}", a, rtol)
            ref, _, _ = section(exe, tmp, f"r{i}", a, rtol / 100)
            err = float(np.max(np.abs(y - ref)))
            if base_cpu is None and name.startswith("eps 1e-4 dopri5-exp"):
                base_cpu = cpu
            rows.append((name, rtol, err, wall, cpu))
        print("section at V0 = 0.015 (1150 crossings); error against the same model at "
              "100x tighter rtol")
        print(f"{'model / method':24s} {'rtol':>7s} {'error':>9s} {'CPU s':>7s} "
              f"{'CPU / eps 1e-4 dopri5-exp':>26s}")
        for name, rtol, err, wall, cpu in rows:
            print(f"{name:24s} {rtol:7.0e} {err:9.2e} {cpu:7.3f} {cpu / base_cpu:26.3f}")
        if fig5:
            print("\nFig. 5 at the paper's scale (400 values x 1150 crossings, 2 threads)")
            res = {}
            for name, a in (("limit", ["--model", "nonsmooth"]), ("smooth eps 1e-4", [])):
                out = os.path.join(tmp, "fig5.h5")
                wall, cpu = run(exe, ["bifurcation", "--threads", "2", *a], out)
                res[name] = (wall, cpu)
                print(f"{name:16s} wall {wall:7.1f} s  CPU {cpu:7.1f} s")
                os.remove(out)
            (lw, lc), (sw, sc) = res["limit"], res["smooth eps 1e-4"]
            print(f"ratio smooth / limit: wall {sw / lw:.2f}, CPU {sc / lc:.2f}")


if __name__ == "__main__":
    main()
