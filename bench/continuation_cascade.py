#!/usr/bin/env python3
"""The cost of a period-doubling cascade run (issue 17), one command:

    .venv/bin/python bench/continuation_cascade.py [--exe build/src/cli/stickslip]
        [--depth 3] [--max-points 20] [--out data/continuation]

Runs, one after the other under `nice -n 5`, the same branch three ways:
the 8-crossing orbit the attractor search finds at V0 = 0.032, continued
down with --stop-at-instability (it loses stability at its period doubling
V0 = 0.0319800674):
  1. plain (the branch alone),
  2. --switch-pd (and the doubled branch of its first period doubling),
  3. --cascade DEPTH (every period doubling, recursively, DEPTH levels).
Each run's CPU (its own rusage, os.wait4) and wall time, the points of
every branch its file holds, and the cascade's switches; the ratios of the
CPU times side by side (the same machine load for the three).  Writes
DIR/orbit_0.032_down_cascade.h5 (the cascade's file, which the report's
continuation scene reads beside the bench's branches), DIR/cascade.json
and DIR/cascade.md.
"""

from __future__ import annotations

import argparse
import datetime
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
    """Per branch of the file: (group, crossings, points, end, special points)."""
    out = []
    with h5py.File(path, "r") as f:
        groups = ["continuation"] + (["continuation_doubled"] if "continuation_doubled" in f
                                     else [])
        cg = f.get("continuation_cascade")
        if cg is not None:
            groups += [f"continuation_cascade/branch_{i}"
                       for i in range(2, int(cg.attrs["branches"]))]
        for g in groups:
            b = f[g]
            names = b["points/type"].attrs.get("names", [])
            names = [names] if isinstance(names, (str, bytes)) else list(names)
            pts = [f"{n.decode() if isinstance(n, bytes) else n} {v:.10f}"
                   for n, v in zip(names, b["points/v0"][()])]
            end = b.attrs["end"]
            out.append({"group": g, "crossings": int(b.attrs["crossings"]),
                        "points": int(len(b["v0"])),
                        "end": end.decode() if isinstance(end, bytes) else str(end),
                        "special": pts})
        sw = []
        if cg is not None:
            s = cg["switches"]
            for i in range(len(s["parent"])):
                sw.append({"parent": int(s["parent"][i]), "point": int(s["point"][i]),
                           "v0": float(s["v0"][i]), "branch": int(s["branch"][i]),
                           "skipped": bool(s["skipped"][i])})
    return out, sw


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", default=str(ROOT / "build/src/cli/stickslip"))
    ap.add_argument("--depth", type=int, default=3)
    ap.add_argument("--max-points", type=int, default=20)
    ap.add_argument("--out", default=str(ROOT / "data/continuation"))
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    base = ["continue", "--branch", "orbit", "--from", 0.032, "--to", 0.025,
            "--stop-at-instability", "--max-points", a.max_points, "-q"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, extra, path in (
                ("plain", [], Path(tmp) / "plain.h5"),
                ("switch-pd", ["--switch-pd"], Path(tmp) / "spd.h5"),
                (f"cascade {a.depth}", ["--cascade", a.depth],
                 out / "orbit_0.032_down_cascade.h5")):
            args = [*base, *extra, "-o", path]
            code, wall, cpu, err = run(a.exe, args)
            if not path.exists():
                print(f"{name}: no file (exit {code}): {err}", file=sys.stderr)
                return 1
            br, sw = facts(path)
            rows.append({"name": name, "args": ["stickslip", *map(str, args)], "exit": code,
                         "wall_seconds": wall, "cpu_seconds": cpu, "branches": br,
                         "switches": sw, "points": sum(b["points"] for b in br)})
            print(f"{name}: exit {code}, {rows[-1]['points']} points in {len(br)} branches, "
                  f"{cpu:.1f} s CPU, {wall:.1f} s wall", flush=True)
    cpu0 = rows[0]["cpu_seconds"]
    res = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
           "command": " ".join([".venv/bin/python", "bench/continuation_cascade.py",
                                *sys.argv[1:]]),
           "load_average": os.getloadavg(), "runs": rows}
    (out / "cascade.json").write_text(json.dumps(res, indent=1) + "\n")
    L = [f"# A period-doubling cascade run ({res['date']})", "",
         f"`{res['command']}`: the three runs one after the other under `nice -n 5` (load "
         f"average at the end {res['load_average'][0]:.1f}: the CPU column is the honest "
         "cost).", "",
         "| run | branches (crossings: points, end, special points) | points | CPU s | "
         "wall s | CPU / plain |", "|---|---|---|---|---|---|"]
    for r in rows:
        br = "; ".join(f"k = {b['crossings']}: {b['points']}, {b['end']}, "
                       f"{', '.join(b['special']) or 'none'}" for b in r["branches"])
        L.append(f"| {r['name']} | {br} | {r['points']} | {r['cpu_seconds']:.1f} | "
                 f"{r['wall_seconds']:.1f} | {r['cpu_seconds'] / cpu0:.2f} |")
    sw = rows[-1]["switches"]
    L += ["", f"The cascade's switches: {len(sw)}: " + "; ".join(
        f"branch {s['parent']} point {s['point']} (V0 = {s['v0']:.10f}) -> "
        f"{'skipped' if s['skipped'] else s['branch']}" for s in sw) + "."]
    (out / "cascade.md").write_text("\n".join(L) + "\n")
    print("\n".join(L))
    return 0


if __name__ == "__main__":
    sys.exit(main())
