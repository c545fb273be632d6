"""The smooth model at several eps against the nonsmooth limit, section by
section, at given values of V0 (bench/nonsmooth_table1.py runs it at Table 1's
12 values; the report's "nonsmooth" scene reads its CSV).

For each V0: `stickslip section` (V1 = 0 rising, SKIP crossings dropped, KEEP
kept) of the smooth model at each eps (its default integrator, dopri5-exp
rtol 1e-9) and of the limit (`--model nonsmooth`), all from the zero state.
Each section is classified by report.section_classify (period k, quasi-
periodic, chaotic, fixed point; the rule and its tolerances are documented
there).  The distance of two sections is the Hausdorff distance of their
point sets in the max norm over the 8 components (V1 is 0 on both).

Where the paper's eps (REF_EPS = 1e-4) and the limit differ qualitatively
(another class or another period), the limit is started again on the eps
attractor (its last kept section point as the initial state) and run for
PERSIST_SKIP + KEEP crossings: the eps attractor persists in the limit when
that run is of eps's class and stays nearer eps's section than the limit's
own zero-state section (both distances are reported).
"""

from __future__ import annotations

import csv
import math
import os
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ._h5.sectionio import read_section_file
from .report.section_classify import classify_set

EPS = (1e-3, 1e-4, 1e-5, 1e-6)
REF_EPS = 1e-4
LIMIT = "limit"
SKIP, KEEP = 1000, 150          # Fig. 5's (section's defaults)
PERSIST_SKIP = 10000            # the restart on the eps attractor: 10x longer than SKIP,
# so a slow drift away from a weakly unstable or non-existent orbit has time to show

MAX_RETURN = 200.0              # --max-time per crossing: the return times at Table 1's
# V0 are below 90 (1150 crossings within section's default max-time 1e5 at each of them)


@dataclass
class Run:
    v0: float
    model: str                  # "eps=1e-04" or LIMIT or "limit from eps=1e-04"
    start: str                  # "zero" or "eps=1e-04 section"
    label: str = ""
    kind: str = ""
    period: int | None = None
    converging: bool = False
    points: int = 0             # distinct section points: the period, or the kept count
    size: float = math.nan      # D, bounding-box diagonal of the section (7 coordinates)
    dist_limit: float = math.nan    # Hausdorff distance to the limit's zero-state section
    dist_ref: float = math.nan      # ... to the eps = REF_EPS section
    status: str = ""
    cpu: float = math.nan
    y: np.ndarray | None = None


def model_name(eps) -> str:
    return LIMIT if eps is None else f"eps={eps:.0e}"


def hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    """Hausdorff distance of the point sets a, b (n x 8), max norm; NaN when
    one is empty (a fixed point: the crossings stopped)."""
    if len(a) == 0 or len(b) == 0:
        return math.nan
    d = np.max(np.abs(a[:, None, :] - b[None, :, :]), axis=2)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def same_class(a: Run, b: Run) -> bool:
    return a.kind == b.kind and a.period == b.period


def _section(exe, tmp, v0, eps, skip, keep, y0=None, name="s") -> Run:
    out = os.path.join(tmp, f"{name}.h5")
    args = [exe, "section", "--v0", repr(v0), "--skip", str(skip), "--keep", str(keep),
            "--max-time", repr(MAX_RETURN * (skip + keep)), "-q", "-o", out]
    args += ["--model", "nonsmooth"] if eps is None else ["--eps", repr(eps)]
    if y0 is not None:
        args += ["--y0", ",".join(repr(float(x)) for x in y0)]
    r = subprocess.run(args, capture_output=True, text=True)
    run = Run(v0=v0, model=model_name(eps),
              start="zero" if y0 is None else f"{model_name(REF_EPS)} section")
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    sf = read_section_file(out, "section")
    s = sf.sets[0]
    c = classify_set(s, sf)
    run.label, run.kind, run.period, run.converging = c.label, c.kind, c.period, c.converging
    run.points = c.period if c.period else s.kept
    run.size, run.status, run.y = c.size, s.status, s.y
    run.cpu = s.cpu_seconds if s.cpu_seconds is not None else math.nan
    os.remove(out)
    return run


def compare(exe, v0s, eps_list=EPS, skip=SKIP, keep=KEEP, persist_skip=PERSIST_SKIP,
            jobs=2):
    """All runs at the V0 values v0s: a list of Run, per V0 the eps runs, the
    limit, and (where REF_EPS differs from the limit) the limit restarted on
    the REF_EPS section."""
    cases = [(v0, eps) for v0 in v0s for eps in (*eps_list, None)]
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(jobs) as pool:
        runs = list(pool.map(lambda ie: _section(exe, tmp, ie[1][0], ie[1][1], skip, keep,
                                                 name=f"z{ie[0]}"), enumerate(cases)))
        by = {(r.v0, r.model): r for r in runs}
        restarts = []
        for v0 in v0s:
            lim = by[(v0, LIMIT)]
            for r in runs:
                if r.v0 == v0:
                    r.dist_limit = hausdorff(r.y, lim.y)
            ref = by.get((v0, model_name(REF_EPS)))
            if ref is not None:
                for r in runs:
                    if r.v0 == v0:
                        r.dist_ref = hausdorff(r.y, ref.y)
                if not same_class(ref, lim) and len(ref.y):
                    restarts.append((v0, ref))
        jobs_again = [(v0, None, ref.y[-1]) for v0, ref in restarts]
        jobs_again += [(v0, e, None) for v0, _ in restarts for e in (REF_EPS, None)]
        again = list(pool.map(lambda iv: _section(exe, tmp, iv[1][0], iv[1][1], persist_skip,
                                                  keep, y0=iv[1][2], name=f"p{iv[0]}"),
                              enumerate(jobs_again)))
        n = len(restarts)
        for (v0, ref), r in zip(restarts, again[:n]):
            r.model = f"{LIMIT} from {model_name(REF_EPS)}"
        for (v0, ref), r in zip(restarts, again[:n]):
            r.dist_ref = hausdorff(r.y, ref.y)
            r.dist_limit = hausdorff(r.y, by[(v0, LIMIT)].y)
        for r in again[n:]:
            r.model += f" skip {persist_skip}"
        for (v0, ref), r, el, ll in zip(restarts, again[:n], again[n::2], again[n + 1::2]):
            for x in (el, ll):
                x.dist_limit, x.dist_ref = hausdorff(x.y, ll.y), hausdorff(x.y, el.y)
        out = []
        for v0 in v0s:
            out += [r for r in runs if r.v0 == v0]
            out += [r for r in again if r.v0 == v0]
        return out


def long_name(model: str, runs) -> str | None:
    """The name of model's long zero-state run among runs, if there is one."""
    for r in runs:
        if r.model.startswith(model + " skip "):
            return r.model
    return None


def persists(r: Run, ref: Run) -> bool:
    """The restart r of the limit on the REF_EPS section stayed on that attractor."""
    return same_class(r, ref) and r.dist_ref < r.dist_limit


def verdicts(runs):
    """Per V0: (v0, differs, differs after the long skip or None, persists or None)."""
    out = []
    for v0 in sorted({r.v0 for r in runs}):
        here = [r for r in runs if r.v0 == v0]
        by = {r.model: r for r in here}
        ref, lim = by.get(model_name(REF_EPS)), by[LIMIT]
        if ref is None:
            continue
        again = by.get(f"{LIMIT} from {model_name(REF_EPS)}")
        el, ll = long_name(model_name(REF_EPS), here), long_name(LIMIT, here)
        out.append((v0, not same_class(ref, lim),
                    None if el is None else not same_class(by[el], by[ll]),
                    None if again is None else persists(again, ref)))
    return out


FIELDS = ("v0", "model", "start", "class", "period", "points", "size", "dist_limit",
          "dist_eps1e-4", "status", "cpu_s")


def rows(runs):
    for r in runs:
        yield (f"{r.v0:g}", r.model, r.start, r.label, r.period or "", r.points,
               f"{r.size:.4g}", f"{r.dist_limit:.3g}", f"{r.dist_ref:.3g}", r.status,
               f"{r.cpu:.3g}")


def write_csv(path, runs) -> None:
    tmp = f"{path}.tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(FIELDS)
        w.writerows(rows(runs))
    os.replace(tmp, path)


def read_csv(path):
    """The rows of write_csv as dicts (strings), for the report scene."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def runs_from_csv(path) -> list:
    """write_csv's rows back as Runs (without the points y), for the report
    scene: the class label gives the kind ("period k ..." periodic, "...
    (converging)" converging)."""
    out = []
    for d in read_csv(path):
        label = d["class"]
        kind = "periodic" if label.startswith("period ") else label

        def num(key):
            return float(d[key]) if d[key] not in ("", "nan") else math.nan
        out.append(Run(v0=float(d["v0"]), model=d["model"], start=d["start"], label=label,
                       kind=kind, period=int(d["period"]) if d["period"] else None,
                       converging="(converging)" in label, points=int(d["points"]),
                       size=num("size"), dist_limit=num("dist_limit"),
                       dist_ref=num("dist_eps1e-4"), status=d["status"], cpu=num("cpu_s")))
    return out


def short_label(r: Run) -> str:
    k = {"fixed point": "FP", "periodic": "P", "quasi-periodic": "QP", "chaotic": "chaos",
         "undetermined": "undet.", "solver failure": "FAIL"}.get(r.kind, r.kind)
    if r.kind == "periodic":
        k += f"{r.period}" + (" conv" if r.converging else "")
    return k


def table(runs) -> str:
    """The comparison as plain text: one line per V0, one column per model
    (class, Hausdorff distance to the limit's section), then the verdicts."""
    v0s = sorted({r.v0 for r in runs})
    models = [m for m in dict.fromkeys(r.model for r in runs) if " " not in m]
    w = 18
    lines = [f"{'V0':>6s}  " + "".join(f"{m:{w}s}" for m in models)
             + f"{'D limit':>8s}  {'1e-4 vs lim':12s}{'long skip':28s}"
             "limit from the eps=1e-04 section"]
    ver = {v: rest for v, *rest in verdicts(runs)}
    for v0 in v0s:
        here = [r for r in runs if r.v0 == v0]
        by = {r.model: r for r in here}
        cells = []
        for m in models:
            r = by[m]
            d = "" if m == LIMIT else f" {r.dist_limit:.1e}"
            cells.append(f"{short_label(r)}{d}".ljust(w))
        d, dl, p = ver.get(v0, (False, None, None))
        el, ll = long_name(model_name(REF_EPS), here), long_name(LIMIT, here)
        lng = ("" if el is None else
               f"{short_label(by[el])} / {short_label(by[ll])} {by[el].dist_limit:.1e}: "
               f"{'DIFFERS' if dl else 'same'}")
        again = by.get(f"{LIMIT} from {model_name(REF_EPS)}")
        tail = ("" if again is None else
                f"{short_label(again)}, {again.dist_ref:.1e} from eps, {again.dist_limit:.1e} "
                f"from limit: {'persists' if p else 'does not persist'}")
        lines.append(f"{v0:6g}  " + "".join(cells) + f"{by[LIMIT].size:8.2g}  "
                     + f"{'DIFFERS' if d else 'same':12s}{lng:28s}{tail}")
    return "\n".join(lines)
