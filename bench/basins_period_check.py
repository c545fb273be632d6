#!/usr/bin/env python3
"""bench/basins_period_check.py OLD_EXE NEW_EXE [--starts N] -- what basins'
period check costs: the same starts of the V0 = 0.01712 slice (docs/cli.md)
with a binary before the check and one with it, alternated in one run, each
start's k, settle time, steps and the file's CPU seconds side by side.

The starts: the first N (default 6) of the 16 x 16 grid's settled starts of
data/basins/basins_v0_0.01712.h5, run one by one (--nx 1 --ny 1 at their
X1, X2), so the costs compare start for start.  Steps do not depend on the
machine's load; CPU seconds do (their ratio less so: the two runs of a
start follow each other).

  .venv/bin/python bench/basins_period_check.py /tmp/before/stickslip build/src/cli/stickslip
"""
import argparse
import pathlib
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
Y0 = "0.0452339,-0.0534987,0.00639834,0.129322,0,-4.97e-06,-1.13e-06,0.00878796"


def one(exe, x, y, d, tag):
    out = pathlib.Path(d) / f"{tag}.h5"
    subprocess.run([exe, "basins", "--v0", "0.01712", "--y0", Y0, "--nx", "1", "--ny", "1",
                    "--x-range", f"{x!r},{x!r}", "--y-range", f"{y!r},{y!r}", "--threads", "1",
                    "-q", "-o", str(out)], check=True)
    with h5py.File(out) as f:
        b = f["basins"]
        return (int(b["crossings_per_period"][0, 0]), float(b["period"][0, 0]),
                float(b["t_settle"][0, 0]), int(b["steps"][0, 0]), float(b["cpu_seconds"][0, 0]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--starts", type=int, default=6)
    a = ap.parse_args()
    with h5py.File(ROOT / "data/basins/basins_v0_0.01712.h5") as f:
        b = f["basins"]
        lab = b["label"][()].ravel()
        xs, ys = b["start_x"][()].ravel(), b["start_y"][()].ravel()
    idx = np.flatnonzero(lab >= 0)[:a.starts]
    tot = {"old": [0, 0.0], "new": [0, 0.0]}
    print(f"{'start':>5} {'X1':>8} {'X2':>8} | {'old k':>5} {'period':>9} {'t_settle':>9} "
          f"{'steps':>9} {'cpu':>6} | {'new k':>5} {'period':>9} {'t_settle':>9} {'steps':>9} "
          f"{'cpu':>6} | steps new/old")
    with tempfile.TemporaryDirectory() as d:
        for p in idx:
            o = one(a.old, float(xs[p]), float(ys[p]), d, f"o{p}")
            n = one(a.new, float(xs[p]), float(ys[p]), d, f"n{p}")
            for tag, r in (("old", o), ("new", n)):
                tot[tag][0] += r[3]
                tot[tag][1] += r[4]
            print(f"{p:5d} {xs[p]:8.4f} {ys[p]:8.4f} | {o[0]:5d} {o[1]:9.5f} {o[2]:9.0f} "
                  f"{o[3]:9d} {o[4]:6.2f} | {n[0]:5d} {n[1]:9.5f} {n[2]:9.0f} {n[3]:9d} "
                  f"{n[4]:6.2f} | {n[3] / o[3]:.3f}")
    print(f"all {len(idx)} starts: steps {tot['old'][0]} -> {tot['new'][0]} "
          f"({tot['new'][0] / tot['old'][0]:.3f}x), CPU {tot['old'][1]:.2f} s -> "
          f"{tot['new'][1]:.2f} s ({tot['new'][1] / tot['old'][1]:.3f}x)")


if __name__ == "__main__":
    sys.exit(main())
