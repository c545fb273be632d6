#!/usr/bin/env python3
"""bench/nonsmooth_lambda7.py -- lambda_1..7 at V0 = 0.002 from 16 replicas each: the
nonsmooth limit at rtol 1e-8 .. 1e-11 and the smooth model at eps = 1e-4, 1e-5, 1e-6
(rtol 1e-8, the default, and 1e-10 at eps = 1e-5, 1e-6).

    nice -n 5 .venv/bin/python bench/nonsmooth_lambda7.py [build/src/cli/stickslip] [--out DIR]
        [--reuse]

Each run is `stickslip lyapunov -q --v0 0.002 --attractor off --replicas 16 --threads 2`
(T = 1e5 after 1e4, replica r from X1 = 1e-4 (r + 1); the first 8 replicas are those of
data/nonsmooth/replicas_v0.002.txt) with the model and tolerance of its row; atol is
rtol / 100.  Prints each exponent's mean over the replicas with the replicas' standard
error, and chi^2 of lambda_6 and lambda_7 about their weighted mean over the limit's rows
and over the limit's and eps = 1e-6's: whether the runs that should agree do so within
their error bars.  About 8 min of CPU (2026-12-21, the shared machine); writes the table
to data/nonsmooth/lambda7_v0.002_replicas16.txt.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNS = [("limit rtol 1e-8", ["--model", "nonsmooth"]),
        ("limit rtol 1e-9", ["--model", "nonsmooth", "--rtol", "1e-9", "--atol", "1e-11"]),
        ("limit rtol 1e-10", ["--model", "nonsmooth", "--rtol", "1e-10", "--atol", "1e-12"]),
        ("limit rtol 1e-11", ["--model", "nonsmooth", "--rtol", "1e-11", "--atol", "1e-13"]),
        ("eps 1e-6 rtol 1e-8", ["--eps", "1e-6"]),
        ("eps 1e-6 rtol 1e-10", ["--eps", "1e-6", "--rtol", "1e-10", "--atol", "1e-12"]),
        ("eps 1e-5 rtol 1e-8", ["--eps", "1e-5"]),
        ("eps 1e-5 rtol 1e-10", ["--eps", "1e-5", "--rtol", "1e-10", "--atol", "1e-12"]),
        ("eps 1e-4 rtol 1e-8", ["--eps", "1e-4"])]
COMMON = ["lyapunov", "-q", "--v0", "0.002", "--attractor", "off", "--replicas", "16",
          "--threads", "2"]


def chi2(rows, names, i):
    v = np.array([m[i] for n, m, s, _ in rows if n in names])
    e = np.array([s[i] for n, m, s, _ in rows if n in names])
    w = 1 / e ** 2
    mu = (w * v).sum() / w.sum()
    return mu, float(((v - mu) ** 2 * w).sum()), len(v) - 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("exe", nargs="?", default=os.path.join(ROOT, "build/src/cli/stickslip"))
    ap.add_argument("--out", default=None, help="keep the files here (default: a temporary "
                    "directory)")
    ap.add_argument("--reuse", action="store_true", help="read the files an earlier run left "
                    "in --out instead of running again")
    a = ap.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="lambda7_")
    os.makedirs(out, exist_ok=True)
    rows = []
    for name, args in RUNS:
        f = os.path.join(out, name.replace(" ", "_") + ".h5")
        if not (a.reuse and os.path.exists(f)):
            r = subprocess.run([a.exe, *COMMON, *args, "-o", f], capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"{name}: exit {r.returncode}: {r.stderr}")
        with h5py.File(f, "r") as h:
            rep = h["lyapunov/replicas/exponents"][:]
            cpu = float(np.sum(h["lyapunov/replicas/cpu_seconds"][:])) \
                if "lyapunov/replicas/cpu_seconds" in h else float("nan")
        rows.append((name, rep.mean(0), rep.std(0, ddof=1) / np.sqrt(len(rep)), cpu))
        print(f"{name}: done ({cpu:.1f} s CPU)", file=sys.stderr)
    lines = ["# " + " ".join(["stickslip", *COMMON]) + " + the row's options; 1e-3 units,",
             "# the mean of 16 replicas (the replicas' standard error)",
             f"{'run':22s} " + " ".join(f"{'lambda_%d' % (i + 1):>15s}" for i in range(7))
             + "   CPU s"]
    for n, m, s, cpu in rows:
        lines.append(f"{n:22s} " + " ".join(f"{m[i] * 1e3:+8.3f}({s[i] * 1e3:.3f})"
                                            for i in range(7)) + f"  {cpu:6.1f}")
    lim = [n for n, *_ in rows if n.startswith("limit")]
    small = lim + [n for n, *_ in rows if n.startswith("eps 1e-6")]
    for lab, g in (("the limit, rtol 1e-8..1e-11", lim),
                   ("the limit and eps 1e-6, every rtol", small)):
        for i in (5, 6):
            mu, c, dof = chi2(rows, g, i)
            lines.append(f"{lab}: lambda_{i + 1} weighted mean {mu * 1e3:+.3f}e-3, chi2 "
                         f"{c:.1f} on {dof} dof")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    with open(os.path.join(ROOT, "data/nonsmooth/lambda7_v0.002_replicas16.txt"), "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
