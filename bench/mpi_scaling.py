#!/usr/bin/env python3
"""MPI scaling of the sweeps and the cost of a 10^4 x 10^2 Lyapunov map (issue 6),
one command:

    .venv/bin/python bench/mpi_scaling.py [--exe build-mpi/src/cli/stickslip]
                                          [--n 24] [--repeats 2] [--out data/mpi_scaling]

Needs a -Dmpi=enabled binary and mpirun.  In one run, on this machine:
  1. scaling: two sweeps, each run as `mpirun -n 1` and `mpirun -n 2` (one
     thread a rank) and without mpirun on 2 threads, in the order
     1 2 T T 2 1 for --repeats 2 so that a drift in the machine's load falls
     on all alike:
       lyapunov-sweep  --n N over V0 in [0.001, 0.05], the quick defaults
       bifurcation     --n N over V0 in [0.001, 0.05], skip 1000, keep 150,
                       rkck rtol 1e-8 (the quick scale of Fig. 5)
     Wall time (time.monotonic) and CPU time (wait4's rusage of mpirun: the
     ranks are its children) per run; speed-up = wall(1 rank) / wall(2 ranks),
     medians over the repeats; every run's datasets are checked identical.
     Other processes' CPU during each run (from /proc/stat, less ours) says
     whether the machine was shared and by how much.
  2. cost per point: the per-point CPU seconds that lyapunov-sweep stores,
     from the scaling sweep (V0), from a V0 x eps grid (6 x 3, eps in
     [5e-5, 2e-4]) and from 3 points at Table 1's length (T = 1e5 after 1e4,
     same method), extrapolated to 10^4 x 10^2 = 10^6 points.
Writes DIR/results.json, DIR/points.csv (every measured point) and
DIR/summary.md (the tables quoted in the README).
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1"}
CLK_TCK = os.sysconf("SC_CLK_TCK")
MAP_POINTS = 10**4 * 10**2


def busy_seconds() -> float:
    """CPU seconds the whole machine has spent busy since boot (/proc/stat)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    user, nice, system, idle, iowait, irq, softirq, steal = (v + [0] * 8)[:8]
    return (user + nice + system + irq + softirq + steal) / CLK_TCK


def timed(cmd: list[str], env: dict) -> dict:
    """Run cmd; wall, our CPU (the process and its waited-for children), the
    others' CPU on the machine meanwhile."""
    b0, t0 = busy_seconds(), time.monotonic()
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.monotonic() - t0
    busy = busy_seconds() - b0
    err = p.stderr.read()
    p.stderr.close()
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit(f"mpi_scaling: {' '.join(cmd)} failed ({code}):\n{err}")
    cpu = ru.ru_utime + ru.ru_stime
    return {"wall": wall, "cpu": cpu, "others_cpu": max(0.0, busy - cpu)}


def datasets(path: Path, group: str) -> dict:
    with h5py.File(path) as f:
        g = f[group]
        return {k: g[k][...] for k in g if k != "cpu_seconds"}


def same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)


def point_costs(path: Path):
    with h5py.File(path) as f:
        g = f["lyapunov_sweep"]
        p1 = g["p1"][:]
        p2 = g["p2"][:] if "p2" in g else None
        cpu, steps, npos = g["cpu_seconds"][...], g["steps"][...], g["n_positive"][...]
    rows = []
    for idx in np.ndindex(cpu.shape):
        rows.append({"v0": float(p1[idx[0]]),
                     "second": float(p2[idx[1]]) if p2 is not None else "",
                     "cpu_seconds": float(cpu[idx]), "steps": int(steps[idx]),
                     "n_positive": int(npos[idx])})
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", default=str(ROOT / "build-mpi/src/cli/stickslip"))
    ap.add_argument("--n", type=int, default=24, help="values per scaling sweep (default 24)")
    ap.add_argument("--repeats", type=int, default=2, help="pairs of 1- and 2-rank runs")
    ap.add_argument("--out", default=str(ROOT / "data/mpi_scaling"))
    args = ap.parse_args()
    exe = str(Path(args.exe).resolve())
    h = subprocess.run([exe, "lyapunov-sweep", "--help"], capture_output=True, text=True)
    if "This build: MPI" not in h.stdout:
        sys.exit(f"mpi_scaling: {exe} is not an MPI build (meson setup -Dmpi=enabled)")
    mpirun = shutil.which("mpirun") or shutil.which("mpiexec")
    if not mpirun:
        sys.exit("mpi_scaling: no mpirun on PATH (apt-get install openmpi-bin)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, **MPI_ENV}
    n = str(args.n)
    sweeps = {
        "lyapunov-sweep": (["lyapunov-sweep", "-q", "--n", n], "lyapunov_sweep"),
        "bifurcation": (["bifurcation", "-q", "--n", n, "--skip", "1000", "--keep", "150",
                         "--method", "rkck"], "bifurcation"),
    }
    configs = [1, 2, "T"]             # ranks, or "T": 2 threads without mpirun
    order = [c for k in range(args.repeats) for c in (configs if k % 2 == 0 else configs[::-1])]
    started = datetime.datetime.now(datetime.timezone.utc)
    load0 = os.getloadavg()
    results = {"scaling": {}, "machine": {
        "cores": os.cpu_count(), "platform": platform.platform(),
        "mpi": h.stdout.strip().splitlines()[-1].removeprefix("This build: ").rstrip("."),
        "load_before": load0,
        "started_utc": started.isoformat(timespec="seconds")}}
    points = []
    with tempfile.TemporaryDirectory(prefix="mpi_scaling-") as tmp:
        tmp = Path(tmp)
        for name, (cmd, group) in sweeps.items():
            runs, ref = [], None
            for k, ranks in enumerate(order):
                f = tmp / f"{name}-{k}.h5"
                if ranks == "T":
                    r = timed([exe, *cmd, "--threads", "2", "-o", str(f)], env)
                else:
                    r = timed([mpirun, "-n", str(ranks), exe, *cmd, "--threads", "1", "-o",
                               str(f)], env)
                r["ranks"] = ranks
                runs.append(r)
                d = datasets(f, group)
                if ref is None:
                    ref = d
                    if name == "lyapunov-sweep":
                        points += [dict(row, sample="scaling line") for row in point_costs(f)]
                elif not same(ref, d):
                    sys.exit(f"mpi_scaling: {name}: run {k} ({ranks} ranks) differs")
                what = "2 threads, no mpirun" if ranks == "T" else f"{ranks} rank(s)"
                print(f"{name}: {what}: wall {r['wall']:.2f} s, CPU {r['cpu']:.2f} s,"
                      f" others {r['others_cpu']:.2f} s", file=sys.stderr)
            thr = {"wall": statistics.median(r["wall"] for r in runs if r["ranks"] == "T"),
                   "cpu": statistics.median(r["cpu"] for r in runs if r["ranks"] == "T")}
            w1 = statistics.median(r["wall"] for r in runs if r["ranks"] == 1)
            w2 = statistics.median(r["wall"] for r in runs if r["ranks"] == 2)
            c1 = statistics.median(r["cpu"] for r in runs if r["ranks"] == 1)
            c2 = statistics.median(r["cpu"] for r in runs if r["ranks"] == 2)
            results["scaling"][name] = {
                "command": " ".join(cmd), "runs": runs, "threads_run": thr,
                "wall_1": w1, "wall_2": w2, "cpu_1": c1, "cpu_2": c2,
                "speedup": w1 / w2, "efficiency": w1 / w2 / 2, "cpu_ratio": c2 / c1,
                "identical": True}
        # the cost of a point away from the V0 line, and at Table 1's length
        f = tmp / "grid.h5"
        grid_cmd = ["lyapunov-sweep", "-q", "--n", "6", "--param2", "eps", "--from2", "5e-5",
                    "--to2", "2e-4", "--n2", "3", "--threads", "2"]
        timed([exe, *grid_cmd, "-o", str(f)], env)
        points += [dict(row, sample="v0 x eps grid") for row in point_costs(f)]
        f = tmp / "long.h5"
        long_cmd = ["lyapunov-sweep", "-q", "--n", "3", "--from", "0.002", "--to", "0.032",
                    "--t-total", "1e5", "--t-transient", "1e4", "--threads", "2"]
        timed([exe, *long_cmd, "-o", str(f)], env)
        points += [dict(row, sample="T = 1e5") for row in point_costs(f)]
        results["cost_commands"] = {"grid": " ".join(grid_cmd), "long": " ".join(long_cmd)}
    results["machine"]["load_after"] = os.getloadavg()
    results["machine"]["seconds"] = (datetime.datetime.now(datetime.timezone.utc)
                                     - started).total_seconds()

    quick = [p["cpu_seconds"] for p in points if p["sample"] != "T = 1e5"]
    long = [p["cpu_seconds"] for p in points if p["sample"] == "T = 1e5"]
    eff = results["scaling"]["lyapunov-sweep"]["efficiency"]
    est = {"points": MAP_POINTS, "quick_mean": statistics.mean(quick),
           "quick_min": min(quick), "quick_max": max(quick),
           "long_mean": statistics.mean(long), "efficiency_2_ranks": eff}
    est["quick_cpu_hours"] = est["quick_mean"] * MAP_POINTS / 3600
    est["long_cpu_hours"] = est["long_mean"] * MAP_POINTS / 3600
    results["estimate"] = est

    with open(out / "points.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["sample", "v0", "second", "cpu_seconds", "steps",
                                           "n_positive"])
        w.writeheader()
        w.writerows(points)
    (out / "results.json").write_text(json.dumps(results, indent=1) + "\n")

    m = results["machine"]
    others = [r["others_cpu"] / (r["wall"] * m["cores"])
              for s in results["scaling"].values() for r in s["runs"]]
    lines = [
        "# MPI scaling of the sweeps and the cost of a 10^4 x 10^2 map",
        "",
        f"`{' '.join(['.venv/bin/python', 'bench/mpi_scaling.py'] + sys.argv[1:])}`, "
        f"{m['started_utc']}, {m['cores']} cores, {m['mpi']}, {m['seconds']:.0f} s.",
        f"Load average before/after: {m['load_before'][0]:.2f} / {m['load_after'][0]:.2f}; "
        f"other processes used {100 * min(others):.0f}-{100 * max(others):.0f} % of the "
        f"{m['cores']} cores during the timed runs"
        + (" (the machine was shared: the ratios are what it gave)." if max(others) > 0.05
           else "."),
        "",
        "| sweep | wall, 1 rank | wall, 2 ranks | speed-up | efficiency | CPU 2 / 1 ranks "
        "| 2 threads, no MPI | others' CPU, % of the cores (runs in order) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, s in results["scaling"].items():
        share = " ".join(f"{r['ranks']}: {100 * r['others_cpu'] / (r['wall'] * m['cores']):.0f}"
                         for r in s["runs"])
        lines.append(f"| `{name}` ({args.n} values) | {s['wall_1']:.1f} s | {s['wall_2']:.1f} s "
                     f"| {s['speedup']:.2f} | {100 * s['efficiency']:.0f} % | "
                     f"{s['cpu_ratio']:.2f} | {s['threads_run']['wall']:.1f} s | {share} |")
    lines += [
        "",
        f"One thread a rank; medians of {args.repeats} runs each; every run's datasets "
        "identical to the first's (checked).",
        "",
        "Cost of a point (CPU seconds, lyapunov-sweep's own `cpu_seconds`; quick defaults: "
        "cvode rtol 1e-8, T = 5e3 after 5e3):",
        "",
        "| sample | points | mean | min | max |",
        "| --- | --- | --- | --- | --- |",
    ]
    for sample in ("scaling line", "v0 x eps grid", "T = 1e5"):
        c = [p["cpu_seconds"] for p in points if p["sample"] == sample]
        lines.append(f"| {sample} | {len(c)} | {statistics.mean(c):.3f} | {min(c):.3f} | "
                     f"{max(c):.3f} |")
    lines += [
        "",
        f"A 10^4 x 10^2 map (10^6 points) at the quick defaults: {est['quick_mean']:.3f} s x "
        f"10^6 = {est['quick_cpu_hours']:.0f} CPU hours; at T = 1e5: {est['long_cpu_hours']:.0f}"
        " CPU hours.  Wall time on P cores, if the values keep every core busy (the "
        f"hand-out costs ~1 ms a value against ~{est['quick_mean']:.1f} s of work):",
        "",
        "| cores | quick defaults | T = 1e5 |",
        "| --- | --- | --- |",
    ]
    for cores in (2, 64, 1024):
        lines.append(f"| {cores} | {est['quick_cpu_hours'] / cores:.1f} h | "
                     f"{est['long_cpu_hours'] / cores:.1f} h |")
    lines.append("")
    (out / "summary.md").write_text("\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
