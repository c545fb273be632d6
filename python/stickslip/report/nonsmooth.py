"""python -m stickslip.report.nonsmooth DIR [--data TABLE.csv]

The nonsmooth scene of the report (issue 18, item 4): the smooth model at
eps = 1e-3 .. 1e-6 against its limit eps -> 0 at Table 1's values of V0,
from bench/nonsmooth_table1.py's CSV (default data/nonsmooth/table1_vs_eps.csv,
written by `nice -n 5 .venv/bin/python bench/nonsmooth_table1.py`, ~45 s; a
command of its own, like the continuation scene, since the 72 sections are
more than a quick reproduction may add).

What it says, every number read from the CSV:
  - the table: each eps's class (report/section_classify.py) and Hausdorff
    distance to the limit's section, per V0; bold where the class differs
    from the limit's;
  - convergence: at each V0 where the limit's section is periodic, the
    distances d(eps) of the eps values whose section is of the limit's class
    and period, consecutive from the smallest eps up (at least two), the
    rate per decade of each step, and d = C eps^p through the two smallest:
    the rate p and the constant C (a fixed point is left out: there the smooth model and the limit are
    the same field, tanh(u/eps) = 1 in double for u >= 0.04 >> eps, and the
    distance is the section's noise; a chaotic section's distance measures
    the sampling of the attractor, not convergence);
  - where the paper's eps = 1e-4 differs qualitatively from the limit: after
    the 1000-crossing transient, after 10000, and whether the eps = 1e-4
    attractor persists in the limit (the limit started on it: bistable);
    where eps = 1e-3 differs.
Writes DIR/nonsmooth.md and DIR/nonsmooth.png (each to a temporary name,
renamed into place); `python -m stickslip.report DIR` includes
DIR/nonsmooth.md in report.md when it is there.

Exit status: 0 success; 2 bad usage or input (the message names the file;
nothing is written); 4 an output could not be written.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from .._h5.atomic import write_text
from ..plot._cli import EXIT_OK, EXIT_OUTPUT, EXIT_USAGE, __version__, run_main

PROG = "python -m stickslip.report.nonsmooth"
ROOT = Path(__file__).resolve().parents[3]
MD_NAME = "nonsmooth.md"
PNG_NAME = "nonsmooth.png"
DATA = ROOT / "data/nonsmooth/table1_vs_eps.csv"
COMMAND = "nice -n 5 .venv/bin/python bench/nonsmooth_table1.py"


class InputError(Exception):
    """An input file is missing or unusable; the message names it."""


def load(path: Path):
    from .. import nonsmooth_compare as nc
    try:
        runs = nc.runs_from_csv(path)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file (run {COMMAND})") from None
    except (KeyError, ValueError) as e:
        raise InputError(f"{path}: not a bench/nonsmooth_table1.py table ({e})") from None
    if not runs:
        raise InputError(f"{path}: no rows")
    for v0 in {r.v0 for r in runs}:
        if not any(r.v0 == v0 and r.model == nc.LIMIT for r in runs):
            raise InputError(f"{path}: V0 = {v0:g} has no limit row")
    return runs


def eps_of(model: str) -> float | None:
    """1e-4 for "eps=1e-04"; None for the limit and the long or restarted runs."""
    if model.startswith("eps=") and " " not in model:
        return float(model[4:])
    return None


def convergence(runs) -> list:
    """Per V0 with a periodic limit: (v0, eps list, distances, p, C,
    converging): the eps whose section has the limit's class and period,
    consecutive from the smallest up (at least two), their distances, and
    d = C eps^p through the two smallest (the asymptotic rate: at larger eps
    the distance saturates, e.g. 2.3e-2 at 1e-3 against 1.7e-2 at 1e-4 at
    V0 = 0.032)."""
    from .. import nonsmooth_compare as nc
    out = []
    for v0 in sorted({r.v0 for r in runs}):
        here = {r.model: r for r in runs if r.v0 == v0}
        lim = here[nc.LIMIT]
        if lim.kind != "periodic":
            continue
        smooth = sorted(((eps_of(m), r) for m, r in here.items() if eps_of(m) is not None),
                        key=lambda e: e[0])
        use = []
        for e, r in smooth:
            if not nc.same_class(r, lim) or not (r.dist_limit > 0):
                break
            use.append((e, r.dist_limit))
        if len(use) < 2:
            continue
        (e0, d0), (e1, d1) = use[0], use[1]
        p = math.log(d1 / d0) / math.log(e1 / e0)
        out.append((v0, [e for e, _ in use], [d for _, d in use], p, d0 / e0 ** p,
                    lim.converging))
    return out


def _table(runs) -> list:
    from .. import nonsmooth_compare as nc
    models = sorted({r.model for r in runs if eps_of(r.model) is not None}, key=eps_of,
                    reverse=True)
    L = ["| V0 | " + " | ".join(f"eps {eps_of(m):.0e}" for m in models) + " | limit (D) |",
         "| --- |" + " --- |" * (len(models) + 1)]
    for v0 in sorted({r.v0 for r in runs}):
        here = {r.model: r for r in runs if r.v0 == v0}
        lim = here[nc.LIMIT]
        cells = []
        for m in models:
            r = here.get(m)
            if r is None:
                cells.append("")
                continue
            c = nc.short_label(r)
            if not nc.same_class(r, lim):
                c = f"**{c}**"
            cells.append(f"{c} {r.dist_limit:.1e}")
        L.append(f"| {v0:g} | " + " | ".join(cells) + f" | {nc.short_label(lim)} "
                 f"({lim.size:.2g}) |")
    return L


def _differences(runs) -> list:
    from .. import nonsmooth_compare as nc
    ref = nc.model_name(nc.REF_EPS)
    L = []
    for v0, differs, long_differs, persists in nc.verdicts(runs):
        if not differs:
            continue
        here = {r.model: r for r in runs if r.v0 == v0}
        e, lim = here[ref], here[nc.LIMIT]
        s = (f"- **V0 = {v0:g}**: after 1000 crossings eps = 1e-4 is {e.label}, the limit "
             f"{lim.label} ({e.dist_limit:.1e} apart)")
        el, ll = nc.long_name(ref, list(here.values())), nc.long_name(nc.LIMIT,
                                                                    list(here.values()))
        if long_differs is None:
            s += "; no longer run"
        elif long_differs:
            s += (f"; after 10000 still {here[el].label} against {here[ll].label}: a "
                  "qualitative difference")
        else:
            s += (f"; after 10000 both {here[ll].label} ({here[el].dist_limit:.1e} apart): "
                  "the difference was a transient")
        again = here.get(f"{nc.LIMIT} from {ref}")
        if again is not None:
            s += (f". The limit started on the eps = 1e-4 section ends {again.label}, "
                  f"{again.dist_ref:.1e} from eps = 1e-4's section and {again.dist_limit:.1e} "
                  "from the limit's own: " + ("the eps = 1e-4 attractor persists in the "
                                              "limit, which is **bistable** here"
                                              if persists else "it does not persist"))
        L.append(s + ".")
    if not L:
        L.append("- none: at every V0 eps = 1e-4 reaches the limit's class and period.")
    e3 = [v0 for v0 in sorted({r.v0 for r in runs})
          if any(r.v0 == v0 and r.model == nc.model_name(1e-3) for r in runs)
          and not nc.same_class(*[next(r for r in runs if r.v0 == v0 and r.model == m)
                                  for m in (nc.model_name(1e-3), nc.LIMIT)])]
    if e3:
        L.append("- eps = 1e-3 differs in class or period from the limit at V0 = "
                 + ", ".join(f"{v:g}" for v in e3) + ".")
    return L


def render(d: Path, runs, data: Path) -> str:
    conv = convergence(runs)
    L = ["### nonsmooth: the smoothing eps against its limit eps -> 0", "",
         f"![distance of the smooth model's sections to the limit's]({PNG_NAME})", "",
         f"From `{data.name}` (`{COMMAND}`): the section (V1 = 0 rising, 1000 crossings "
         "dropped, 150 kept, from the zero state) of the smooth model at each eps "
         "(dopri5-exp rtol 1e-9) and of the limit (`--model nonsmooth`) at Table 1's values "
         "of V0, each classified (P k: period k, conv: still converging, QP: "
         "quasi-periodic, FP: fixed point); beside each class the Hausdorff distance (max "
         "norm) of its section to the limit's; bold: another class or period than the "
         "limit's; D: the size of the limit's section.", ""]
    L += _table(runs) + ["", "#### Convergence to the limit", ""]
    if conv:
        L += ["Where the limit's section is periodic: the distances of the eps whose "
              "section has the limit's class and period (from the smallest up), the rate "
              "of each decade (log10 of the ratio), and d = C eps^p through the two smallest "
              "eps:", "",
              "| V0 | eps | distances | rate per decade | rate p | constant C |",
              "| --- | --- | --- | --- | --- | --- |"]
        for v0, es, ds, p, c, cv in conv:
            dec = [math.log10(ds[i + 1] / ds[i]) / math.log10(es[i + 1] / es[i])
                   for i in range(len(ds) - 1)]
            L.append(f"| {v0:g}{' (converging)' if cv else ''} | "
                     + ", ".join(f"{e:.0e}" for e in es) + " | "
                     + ", ".join(f"{x:.2e}" for x in ds) + " | "
                     + ", ".join(f"{x:.2f}" for x in dec) + f" | {p:.2f} | {c:.3g} |")
        ps = [p for *_, p, _, _ in conv]
        L += ["", f"Asymptotic rate {min(ps):.2f} .. {max(ps):.2f} (median "
              f"{float(np.median(ps)):.2f}), constant {min(c for *_, c, _ in conv):.3g} .. "
              f"{max(c for *_, c, _ in conv):.3g}: about first order in eps, a little below. "
              "Fixed "
              "points are left out (the same field in both models: their distance is the "
              "section's noise) and so are chaotic sections (their distance measures the "
              "sampling of the attractor)."]
    else:
        L.append("No V0 with a periodic limit and two eps of its class: no fit.")
    L += ["", "#### Where the paper's eps = 1e-4 differs qualitatively from the limit", ""]
    L += _differences(runs)
    # the figure last: a bad input above leaves nothing written
    from ..plot.plotting import save_png
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    fig = Figure(figsize=(6.4, 4.4))
    ax = fig.add_subplot(1, 1, 1)
    from .. import nonsmooth_compare as nc
    for v0, es, ds, p, c, _ in conv:
        allr = sorted(((eps_of(r.model), r) for r in runs
                       if r.v0 == v0 and eps_of(r.model) is not None), key=lambda e: e[0])
        line, = ax.loglog([e for e, r in allr], [r.dist_limit for e, r in allr], "o",
                          mfc="none", label=None)
        ax.loglog(es, ds, "o", color=line.get_color(),
                  label=f"V0 = {v0:g}: p = {p:.2f}, C = {c:.3g}")
        eg = np.array([min(es), max(es)])
        ax.loglog(eg, c * eg ** p, "-", color=line.get_color(), lw=1)
    ax.set_xlabel("eps")
    ax.set_ylabel("Hausdorff distance to the limit's section")
    ax.set_title("smooth model -> limit (filled: the limit's class; line: C eps^p)",
                 fontsize=10)
    if conv:
        ax.legend(fontsize=8)
    save_png(fig, d / PNG_NAME)
    return "\n".join(L).rstrip() + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog=PROG, description="Write DIR/nonsmooth.md and DIR/nonsmooth.png: the smooth "
        "model at eps = 1e-3 .. 1e-6 against the nonsmooth limit at Table 1's V0 (the "
        "convergence rate and constant, where eps = 1e-4 differs qualitatively).",
        epilog="Exit status: 0 success, 2 bad usage or input (nothing written), 4 output error.")
    ap.add_argument("dir", metavar="DIR", help="the report directory")
    ap.add_argument("--data", metavar="TABLE.csv", default=str(DATA),
                    help="bench/nonsmooth_table1.py's table (default "
                    "data/nonsmooth/table1_vs_eps.csv)")
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    a = ap.parse_args(argv)
    d = Path(a.dir)
    if not d.is_dir():
        print(f"{PROG}: {d}: not a directory", file=sys.stderr)
        return EXIT_USAGE
    try:
        runs = load(Path(a.data))
        text = render(d, runs, Path(a.data))
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as e:
        print(f"{PROG}: {getattr(e, 'filename', None) or d}: cannot write "
              f"({e.strerror or e})", file=sys.stderr)
        return EXIT_OUTPUT
    try:
        write_text(d / MD_NAME, text)
    except OSError as e:
        print(f"{PROG}: {d / MD_NAME}: cannot write ({e.strerror or e})", file=sys.stderr)
        return EXIT_OUTPUT
    return EXIT_OK


if __name__ == "__main__":
    run_main(main)
