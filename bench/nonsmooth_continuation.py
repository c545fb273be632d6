#!/usr/bin/env python3
"""The cost of continuation in the limit eps -> 0 against the smooth model
(issue 18), side by side in one run, one command:

    nice -n 5 .venv/bin/python bench/nonsmooth_continuation.py
        [--exe build/src/cli/stickslip] [--max-points 30] [--jobs 2]
        [--out DIR (default: a temporary directory)]

Each branch is continued twice with `stickslip continue`, once on the
smooth model (eps = 1e-4, the return maps and the monodromy by rk8pd) and
once with `--model nonsmooth` (the maps' state by nonsmooth-dopri5, each
mode's variational equations by rk8pd, saltation matrices at the
switches), the same orbit_rtol (1e-11), steps and --max-points:
  eq     equilibria, V0 = 0.05 -> 0.03 (through the Hopf point 0.0349590542)
  p1     the period-1 orbit the attractor search finds at 0.02, down to
         0.0155 (its Neimark-Sacker point)
  p1up   the same period-1 orbit from 0.02 up to 0.024 (at 0.025 the two
         models' zero states reach different attractors: period 11 at
         eps = 1e-4, period 1 in the limit)
  p5     the period-5 orbit of V0 = 0.015 (the smooth model's attractor
         from the zero state; the limit's B, started from the same
         state: the smooth model's section after 1000 crossings), down to
         0.0145
For each: points, CPU (the child's own rusage, os.wait4, so that --jobs
runs do not count each other), CPU per point and the ratio smooth / limit
per point.  The search's cost is in the CPU (it is part of a `continue`
run); the points differ between the models where their branches differ.
Prints a table and writes DIR/results.json.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parents[1]


def run(exe, args):
    """(exit code, wall s, CPU s of the child, stderr)."""
    with tempfile.TemporaryFile("w+") as err:
        t0 = time.monotonic()
        p = subprocess.Popen(["nice", "-n", "5", exe, *map(str, args)],
                             stdout=subprocess.DEVNULL, stderr=err, text=True)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.monotonic() - t0
        err.seek(0)
        return os.waitstatus_to_exitcode(status), wall, ru.ru_utime + ru.ru_stime, \
            err.read().strip()


def facts(path):
    with h5py.File(path) as f:
        g = f["continuation"]
        names = [n.decode() if isinstance(n, bytes) else str(n)
                 for n in (g["points/type"].attrs.get("names", []) if len(g["points/v0"])
                           else [])]
        if isinstance(names, str):
            names = [names]
        pts = [f"{n} {v:.6g}" for n, v in zip(list(names), g["points/v0"][()])]
        end = g.attrs["end"]
        return {"points": int(len(g["v0"])), "crossings": int(g.attrs["crossings"]),
                "special": pts, "end": end.decode() if isinstance(end, bytes) else str(end)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", default=str(ROOT / "build/src/cli/stickslip"))
    ap.add_argument("--max-points", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    out = Path(a.out) if a.out else Path(tempfile.mkdtemp(prefix="ns_cont_"))
    out.mkdir(parents=True, exist_ok=True)
    # the period-5 start: the smooth model's section after 1000 crossings
    sec = out / "start_015.h5"
    rc, _, _, err = run(a.exe, ["section", "--v0", 0.015, "--skip", 999, "--keep", 1, "-q",
                                "-o", sec])
    if rc:
        sys.exit(f"section: {err}")
    with h5py.File(sec) as f:
        y15 = ",".join(repr(float(t)) for t in f["section/y"][-1])
    mp = ["--max-points", a.max_points]
    cases = {
        "eq": ["--from", 0.05, "--to", 0.03, *mp],
        "p1": ["--branch", "orbit", "--from", 0.02, "--to", 0.0155, *mp],
        "p1up": ["--branch", "orbit", "--from", 0.02, "--to", 0.024, *mp],
        "p5": ["--branch", "orbit", "--from", 0.015, "--to", 0.0145, "--y0", y15, *mp],
    }
    jobs = [(name, model) for name in cases for model in ("smooth", "nonsmooth")]

    def one(job):
        name, model = job
        path = out / f"{name}_{model}.h5"
        extra = ["--model", "nonsmooth"] if model == "nonsmooth" else []
        rc, wall, cpu, err = run(a.exe, ["continue", *cases[name], *extra, "-q", "-o", path])
        r = {"name": name, "model": model, "exit": rc, "wall_seconds": wall,
             "cpu_seconds": cpu, "message": err.splitlines()[-1] if err else ""}
        if path.exists():
            r.update(facts(path))
        return r

    t0 = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        results = list(ex.map(one, jobs))
    wall = time.monotonic() - t0
    by = {(r["name"], r["model"]): r for r in results}
    print(f"continue, smooth (eps = 1e-4) against the limit, --max-points {a.max_points}, "
          f"{a.jobs} jobs, {wall:.1f} s wall in all")
    print(f"{'branch':6s}  {'model':9s}  {'k':>3s}  {'points':>6s}  {'CPU s':>7s}  "
          f"{'CPU/pt':>7s}  {'smooth/limit':>12s}  end; special points")
    for name in cases:
        s, n = by[(name, "smooth")], by[(name, "nonsmooth")]
        for r in (s, n):
            pts = r.get("points", 0)
            per = r["cpu_seconds"] / pts if pts else float("nan")
            r["cpu_per_point"] = per
            ratio = ""
            if r is n and s.get("points") and pts:
                r["ratio_per_point"] = s["cpu_seconds"] / s["points"] / per
                ratio = f"{r['ratio_per_point']:.1f}x"
            print(f"{name:6s}  {r['model']:9s}  {r.get('crossings', 0):3d}  {pts:6d}  "
                  f"{r['cpu_seconds']:7.2f}  {per:7.3f}  {ratio:>12s}  {r.get('end', '?')}; "
                  f"{', '.join(r.get('special', []))}")
    tot = {m: sum(by[(c, m)]["cpu_seconds"] for c in cases) for m in ("smooth", "nonsmooth")}
    print(f"total CPU: smooth {tot['smooth']:.1f} s, limit {tot['nonsmooth']:.1f} s "
          f"({tot['smooth'] / tot['nonsmooth']:.1f}x)")
    (out / "results.json").write_text(json.dumps({"results": results, "wall_seconds": wall,
                                                  "cpu_total": tot}, indent=1))
    print(f"files: {out}")


if __name__ == "__main__":
    main()
