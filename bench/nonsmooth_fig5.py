#!/usr/bin/env python3
"""bench/nonsmooth_fig5.py -- issue 18's performance goal: the limit's Fig. 5 at the
paper's scale in under 30 s wall on 2 cores at a section accuracy of 1e-9 or better.

    nice -n 5 .venv/bin/python bench/nonsmooth_fig5.py [build/src/cli/stickslip]
        [--rtols 2.5e-10,5e-10,1e-9,2e-9] [--threads 2] [--goal 1e-9] [--no-reference]
        [--n 400]

1. The cheapest tolerance.  For each rtol (atol = rtol / 100, as bench/nonsmooth.py)
   the section of the limit (`section --model nonsmooth`: 1000 crossings dropped, 150
   kept, V1 = 0 rising, the zero state) at the values of Table 1 where the limit's
   section is periodic after the transient (0.015 0.02 0.025 0.032 0.04 0.05;
   docs/nonsmooth.md) against a reference of the same model at 100x tighter rtol and
   atol: the error is the largest difference of a point's component (max norm, 150
   points); on a chaotic section it would measure the chaos (errors grow as
   e^{lambda t} over 1000 crossings), not the integration, so those V0 are left out
   (0.005 too: still in its chaotic transient at 1000 crossings, 0.2 at every rtol).
   The chosen rtol is the loosest whose error is <= --goal at all of them; the
   loosest that reaches it at V0 = 0.015 alone (bench/nonsmooth.py's measure) is
   printed too.
2. Fig. 5 at the paper's scale (`bifurcation --model nonsmooth`, --n values of V0 in
   [0.001, 0.05], 150 points after 1000 each) with --threads at the chosen rtol (and
   at 1e-9, the command's default, when another rtol was chosen): wall (elapsed time
   of the child process), CPU (its user + system time), CPU / wall.
3. Unless --no-reference: the same Fig. 5 at 100x tighter rtol and atol, and the
   chosen run's error against it at every V0 whose reference section is periodic
   (its last point returns within 1e-6, relative, after k <= 64 crossings; the others
   are chaotic, see 1.): how many V0 are periodic, the median error, how many are
   within the goal, within 1e-6 (weakly stable orbits, whose error grows as
   1 / (1 - |mu|)) and beyond (the two runs on different attractors of a multistable
   V0, or a transient not over after 1000 crossings: not an integration error of the
   section, so not part of the goal; listed with their periods).
The goal's verdict: the wall of 2. at the rtol of 1. (accuracy at Table 1's periodic V0).

Prints the tables and `goal met` / `goal not met`; the numbers in docs/nonsmooth.md
come from it.  Timings are only meaningful on a quiet machine (wall); the CPU times
and ratios are what a loaded one can compare.
"""
import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PERIODIC_V0 = (0.015, 0.02, 0.025, 0.032, 0.04, 0.05)
WALL_GOAL = 30.0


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


def tol_args(rtol):
    return ["--model", "nonsmooth", "--rtol", repr(rtol), "--atol", repr(rtol / 100)]


def section(exe, tmp, v0, rtol):
    out = os.path.join(tmp, f"s_{v0}_{rtol}.h5")
    _, cpu = run(exe, ["section", "--v0", repr(v0), *tol_args(rtol)], out)
    with h5py.File(out, "r") as f:
        y = f["section/y"][:]
    os.remove(out)
    return y, cpu


def fig5(exe, tmp, rtol, threads, n):
    out = os.path.join(tmp, f"fig5_{rtol}.h5")
    wall, cpu = run(exe, ["bifurcation", "--threads", str(threads), "--n", str(n),
                          *tol_args(rtol)], out)
    with h5py.File(out, "r") as f:
        v0, y, kept = f["bifurcation/v0"][:], f["bifurcation/y"][:], f["bifurcation/kept"][:]
    os.remove(out)
    return wall, cpu, v0, y, kept


def periodic(pts, tol=1e-6, kmax=64):
    """The smallest k <= kmax with the last point within tol (relative max norm)
    of the one k crossings before, or 0."""
    last = pts[-1]
    scale = max(np.max(np.abs(last)), 1e-300)
    for k in range(1, min(kmax, len(pts) - 1) + 1):
        if np.max(np.abs(last - pts[-1 - k])) <= tol * scale:
            return k
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    p.add_argument("exe", nargs="?", default=os.path.join(ROOT, "build/src/cli/stickslip"))
    p.add_argument("--rtols", default="2.5e-10,5e-10,1e-9,2e-9")
    p.add_argument("--goal", type=float, default=1e-9)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--n", type=int, default=400)
    p.add_argument("--no-reference", action="store_true")
    a = p.parse_args()
    rtols = sorted(float(r) for r in a.rtols.split(","))
    with tempfile.TemporaryDirectory() as tmp:
        print("1. section accuracy of the limit against 100x tighter rtol, 1150 crossings "
              "(max |difference|; CPU of the run)")
        print(f"{'V0':>6s}" + "".join(f"{r:>18.2g}" for r in rtols))
        worst = {r: 0.0 for r in rtols}
        at015 = {}
        refs = {}
        for v0 in PERIODIC_V0:
            row = f"{v0:6.3f}"
            for r in rtols:
                y, cpu = section(a.exe, tmp, v0, r)
                key = (v0, r / 100)
                if key not in refs:
                    refs[key] = section(a.exe, tmp, v0, r / 100)[0]
                err = float(np.max(np.abs(y - refs[key])))
                worst[r] = max(worst[r], err)
                if v0 == 0.015:
                    at015[r] = err
                row += f"  {err:8.1e} {cpu:6.3f}s"
            print(row)
        print(f"{'max':>6s}" + "".join(f"  {worst[r]:8.1e}        " for r in rtols))
        ok = [r for r in rtols if worst[r] <= a.goal]
        if not ok:
            print(f"no rtol of {a.rtols} reaches {a.goal:g}")
            return 1
        chosen = max(ok)
        ok015 = [r for r in rtols if at015.get(r, np.inf) <= a.goal]
        if ok015:
            print(f"at V0 = 0.015 alone: rtol {max(ok015):g} reaches {a.goal:g}")
        print(f"chosen rtol {chosen:g} (atol {chosen / 100:g}): the loosest with error <= "
              f"{a.goal:g} at every V0 above\n")

        print(f"2. Fig. 5 of the limit: {a.n} values of V0 x 1150 crossings, "
              f"--threads {a.threads}")
        runs = {}
        for r in sorted({chosen, 1e-9}, reverse=True):
            wall, cpu, v0s, y, kept = fig5(a.exe, tmp, r, a.threads, a.n)
            runs[r] = (v0s, y, kept)
            print(f"rtol {r:7.2g}: wall {wall:7.1f} s  CPU {cpu:7.1f} s  CPU / wall "
                  f"{cpu / wall:4.2f}" + ("  (the chosen)" if r == chosen else ""))
            if r == chosen:
                chosen_wall = wall
        acc_ok = True
        if not a.no_reference:
            rr = chosen / 100
            wall, cpu, v0s, yref, kref = fig5(a.exe, tmp, rr, a.threads, a.n)
            print(f"reference rtol {rr:7.2g}: wall {wall:7.1f} s  CPU {cpu:7.1f} s")
            v0c, yc, kc = runs[chosen]
            errs, nper = [], 0
            for i in range(len(v0s)):
                if kref[i] != yref.shape[1] or kc[i] != yc.shape[1]:
                    continue
                if periodic(yref[i]):
                    nper += 1
                    errs.append((float(np.max(np.abs(yc[i] - yref[i]))), v0s[i]))
            errs.sort(reverse=True)
            print(f"\n3. Fig. 5's section accuracy at rtol {chosen:g}: {nper} of {len(v0s)} "
                  f"V0 periodic in the reference (the others chaotic: not comparable)")
            if errs:
                e = np.array([x for x, _ in errs])
                print(f"   median error {np.median(e):.1e}; <= {a.goal:g}: {np.sum(e <= a.goal)}"
                      f", in ({a.goal:g}, 1e-6]: {np.sum((e > a.goal) & (e <= 1e-6))} (weakly "
                      f"stable orbits: the error grows as 1 / (1 - |mu|)), > 1e-6: "
                      f"{np.sum(e > 1e-6)}")
                big = [(x, v) for x, v in errs if x > 1e-6]
                if big:
                    i_of = {float(v): i for i, v in enumerate(v0s)}
                    words = []
                    for x, v in big[:12]:
                        i = i_of[float(v)]
                        kc, kr = periodic(yc[i]), periodic(yref[i])
                        words.append(f"{v:.5f} ({x:.1e}, k {kc or '-'} / {kr})")
                    print("   > 1e-6 (V0, error, period of the run / of the reference: another "
                          "attractor, or a transient not over after 1000 crossings, where the "
                          "two tolerances end apart): " + ", ".join(words)
                          + (" ..." if len(big) > 12 else ""))
        met = chosen_wall < WALL_GOAL and acc_ok
        print(f"\ngoal (< {WALL_GOAL:g} s wall, accuracy <= {a.goal:g} at Table 1's periodic "
              "V0, 1.): "
              f"{'met' if met else 'not met'} (wall {chosen_wall:.1f} s on this machine "
              f"now: load {os.getloadavg()[0]:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
