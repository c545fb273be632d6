#!/usr/bin/env python3
"""The cost of continuation against a Fig. 5 sweep (issue 17), one command:

    .venv/bin/python bench/continuation.py [--exe build/src/cli/stickslip]
        [--max-points 30] [--stop-at-instability] [--jobs 2] [--no-sweep]
        [--out data/continuation]

The issue's measurement: `--max-points 1000 --stop-at-instability` (each
branch until it ends or loses stability).  Runs with `stickslip continue`,
--jobs at a time (default 2: the branches are independent, one core each;
the longest first):
  1. the equilibrium branch from V0 = 0.05 down to 0.03 (past its loss of
     stability at the Hopf point V0* = 0.0349590542);
  2. the periodic branches of the orbits the attractor search finds at
     V0 = 0.015, 0.02, 0.025 and 0.032, each continued down (towards 0.001)
     and then up (towards 0.05, from the orbit the down run found: one
     search a V0) for at most --max-points points: each ends at a
     bound, a failure, or the point limit; where it loses stability is
     read from its file (the first special point after which n_unstable >
     0), and the points and CPU up to there are reported beside the run's.
     With --stop-at-instability every run (the equilibria too, which then
     stop at the Hopf point instead of 0.03) ends there: the issue's
     measurement, "continued until they end or lose stability".
Each run's wall time (time.monotonic) and CPU (its own rusage, os.wait4),
its points, its special points and how it ended; the whole group's wall
time (what a user waits for); then, in the same run and after the group,
the Fig. 5 sweep at the paper's scale (`stickslip bifurcation --threads 2`:
400 values of V0, skip 1000, keep 150, the default method), so that the
two costs are measured side by side under the same load (--no-sweep: skip
it and quote docs/cli.md's measurement, 125.0 s CPU, 62.7 s wall; the
summary says which).  Writes DIR/*.h5 (every branch), DIR/results.json and
DIR/summary.md.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
ORBITS = (0.015, 0.02, 0.025, 0.032)
KNOWN_SWEEP = {"cpu_seconds": 125.0, "wall_seconds": 62.7,
               "source": "docs/cli.md (December 2026, this machine, 2 threads)"}


def run(exe, args):
    """(exit code, wall s, CPU s of the child, stderr).  The child's own
    rusage (os.wait4; nice execs the binary in the same process), so that
    runs in parallel threads do not count each other's CPU."""
    with tempfile.TemporaryFile("w+") as err:
        t0 = time.monotonic()
        p = subprocess.Popen(["nice", "-n", "5", exe, *map(str, args)],
                             stdout=subprocess.DEVNULL, stderr=err, text=True)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.monotonic() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        return p.returncode, wall, ru.ru_utime + ru.ru_stime, err.read().strip()


def branch_facts(path):
    with h5py.File(path) as f:
        g = f["continuation"]
        p = g["v0"][()]
        nu = g["n_unstable"][()]
        names = [n.decode() if isinstance(n, bytes) else str(n)
                 for n in np.atleast_1d(g["points/type"].attrs.get("names", []))] \
            if len(g["points/v0"]) else []
        pts = [{"type": t, "v0": float(v), "after": int(a)}
               for t, v, a in zip(names, g["points/v0"][()], g["points/after"][()])]
        end = g.attrs["end"]
        end = end.decode() if isinstance(end, bytes) else str(end)
        lost = None   # the first special point where the branch goes from stable to unstable
        for q in pts:
            if nu[q["after"]] == 0 and nu[q["after"] + 1] > 0:
                lost = q
                break
        return {"points": int(len(p)), "v0_first": float(p[0]), "v0_last": float(p[-1]),
                "stable_at_start": bool(nu[0] == 0), "special": pts, "end": end,
                "lost_stability": lost,
                "points_to_loss": (lost["after"] + 2) if lost else None,
                "crossings": int(g.attrs["crossings"]),
                "period_first": float(g["period"][0]),
                "cpu_seconds_file": float(f.attrs.get("cpu_seconds", float("nan")))}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", default=str(ROOT / "build/src/cli/stickslip"))
    ap.add_argument("--max-points", type=int, default=30)
    ap.add_argument("--stop-at-instability", action="store_true",
                    help="end every branch at its first loss of stability")
    ap.add_argument("--sweep", action="store_true", default=True,
                    help="run the Fig. 5 sweep at the paper's scale after the branches "
                         "(~125 s CPU; the default)")
    ap.add_argument("--no-sweep", dest="sweep", action="store_false",
                    help="skip it: quote docs/cli.md's measurement")
    ap.add_argument("--jobs", type=int, default=2,
                    help="branches run at a time (default 2, the machine's cores)")
    ap.add_argument("--search-both", action="store_true",
                    help="an attractor search for each direction (default: one a V0, the "
                         "up branch starting from the orbit the down branch's search found)")
    ap.add_argument("--out", default=str(ROOT / "data/continuation"))
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    def one(name, args):
        h5 = out / f"{name}.h5"
        if h5.exists():
            h5.unlink()   # a stale file would pass for this run's
        if a.stop_at_instability:
            args = [*args, "--stop-at-instability"]
        code, wall, cpu, err = run(a.exe, ["continue", *args, "-q", "-o", h5])
        rec = {"name": name, "args": ["stickslip", "continue", *map(str, args)], "exit": code,
               "wall_seconds": wall, "cpu_seconds": cpu, "stderr": err[-400:]}
        if h5.exists():
            rec.update(branch_facts(h5))
        print(f"{name}: exit {code}, {wall:.1f} s wall, {cpu:.1f} s CPU, "
              f"{rec.get('points', 0)} points, end {rec.get('end')}, "
              f"lost stability at {rec.get('lost_stability')}", flush=True)
        return rec

    def orbit_pair(v):
        """The orbit at v both ways: down from the attractor search, then up
        from the orbit it found (--start y0 --crossings k --y0 its point on
        the section: Newton starts on the converged orbit), one search a V0
        (--search-both: a search for each direction, as before)."""
        base = ["--branch", "orbit", "--from", v, "--max-points", a.max_points]
        down = one(f"orbit_{v}_down", [*base, "--to", 0.001])
        up_args = [*base, "--to", 0.05]
        if not a.search_both and down.get("points"):
            with h5py.File(out / f"orbit_{v}_down.h5") as f:
                x0 = f["continuation/x"][0]
                k = int(f["continuation"].attrs["crossings"])
            up_args += ["--start", "y0", "--crossings", k,
                        "--y0", ",".join(repr(float(q)) for q in x0)]
        return [down, one(f"orbit_{v}_up", up_args)]

    # the longest first (bench measurements), so that 2 workers end together:
    # 0.015 (~29 s CPU) on one core, the rest (~30 s) on the other
    tasks = [(orbit_pair, v) for v in (0.015, 0.025, 0.032, 0.02)]
    tasks.append((lambda _: [one("equilibria", ["--from", 0.05, "--to", 0.03])], None))
    t_group = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futs = [pool.submit(fn, arg) for fn, arg in tasks]
        done = [f.result() for f in futs]
    group_wall = time.monotonic() - t_group
    runs = [r for d in done for r in d]
    # the largest task's CPU: on free cores the group's wall is at least
    # this and about max(it, total CPU / jobs)
    task_cpu = max(sum(r["cpu_seconds"] for r in d) for d in done)
    runs.sort(key=lambda r: ["equilibria", *(f"orbit_{v}_{t}" for v in ORBITS
                                              for t in ("down", "up"))].index(r["name"]))
    sweep = dict(KNOWN_SWEEP, measured=False)
    if a.sweep:
        with tempfile.TemporaryDirectory() as tmp:   # the sweep's cost, not its file
            code, wall, cpu, err = run(a.exe, ["bifurcation", "--threads", 2, "-q", "-o",
                                               Path(tmp) / "fig5_paper.h5"])
        sweep = {"cpu_seconds": cpu, "wall_seconds": wall, "exit": code, "measured": True,
                 "source": "stickslip bifurcation --threads 2 (400 values, skip 1000, "
                           "keep 150)"}
    tot_wall = sum(r["wall_seconds"] for r in runs)
    tot_cpu = sum(r["cpu_seconds"] for r in runs)
    load = os.getloadavg()
    res = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
           "machine": platform.node(), "cpus": os.cpu_count(), "loadavg_end": load,
           "command": " ".join([".venv/bin/python", "bench/continuation.py", *sys.argv[1:]]),
           "max_points": a.max_points, "runs": runs, "sweep": sweep,
           "jobs": a.jobs, "group_wall_seconds": group_wall,
           "largest_task_cpu_seconds": task_cpu,
           "total_wall_seconds": tot_wall, "total_cpu_seconds": tot_cpu,
           "total_points": sum(r.get("points", 0) for r in runs)}
    (out / "results.json").write_text(json.dumps(res, indent=1) + "\n")
    lines = [f"# Continuation against a Fig. 5 sweep ({res['date']})", "",
             f"`{res['command']}`; {a.jobs} process(es) at a time under `nice -n 5` on a "
             f"{os.cpu_count()}-core machine shared with other work (load average at the end "
             f"{load[0]:.1f}: wall times include waiting for a core; the CPU "
             "column is the honest cost).", "",
             "| run | points | end | special points | lost stability at | points to loss | "
             "wall s | CPU s |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        sp = ", ".join(f"{q['type']} {q['v0']:.9g}" for q in r.get("special", [])) or "none"
        lost = r.get("lost_stability")
        lines.append(f"| {r['name']} (k = {r.get('crossings', '?')}) | {r.get('points', 0)} | "
                     f"{r.get('end', 'exit ' + str(r['exit']))} | {sp} | "
                     f"{(lost['type'] + ' ' + format(lost['v0'], '.9g')) if lost else '-'} | "
                     f"{r.get('points_to_loss') or '-'} | {r['wall_seconds']:.1f} | "
                     f"{r['cpu_seconds']:.1f} |")
    lines += ["", f"All continuation runs: {group_wall:.1f} s wall for the group ({a.jobs} at a "
              f"time; the runs' own walls sum to {tot_wall:.1f} s), {tot_cpu:.1f} s CPU, "
              f"{res['total_points']} points; the largest task (one V0 both ways) "
              f"{task_cpu:.1f} s CPU, so on {a.jobs} free cores the group would take about "
              f"max({task_cpu:.1f}, {tot_cpu:.1f} / {a.jobs}) = "
              f"{max(task_cpu, tot_cpu / max(1, a.jobs)):.1f} s wall (an estimate from CPU "
              "times, not a measurement).",
              f"A Fig. 5 sweep at the paper's scale: {sweep['cpu_seconds']:.1f} s CPU, "
              f"{sweep['wall_seconds']:.1f} s wall ({'measured in this run' if sweep['measured'] else 'not run here'}: "
              f"{sweep['source']}).",
              f"Ratio continuation / sweep: {tot_cpu / sweep['cpu_seconds']:.2f} in CPU, "
              f"{group_wall / sweep['wall_seconds']:.2f} in wall.", ""]
    (out / "summary.md").write_text("\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
