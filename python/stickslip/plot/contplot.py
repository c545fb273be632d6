"""The continuation figure: branches of `stickslip continue` (a coordinate
of the equilibrium, or of the orbit's point on the section V1 = 0 rising,
against the continued parameter), stable parts solid and unstable parts
dashed, the special points marked and labelled, over the section points of
a Fig. 5 sweep when one is given (small black dots, as bifplot's diagram).

A periodic orbit of k crossings meets the section k times; its branch
shows the one point the continuation follows, so over the sweep's k dots
per V0 it lies on one of them.

Drawn with matplotlib's object API on the Agg canvas, as plotting.py.
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .._h5.state import label
from .bifplot import DOT_SIZE
from .plotting import distinct_colors

# a marker and a short label per special point's type
MARKERS = {"fold": ("s", "LP"), "Hopf": ("D", "H"), "period doubling": ("v", "PD"),
           "Neimark-Sacker": ("o", "NS"), "branch point": ("^", "BP")}


def branch_label(cf) -> str:
    """'equilibria' or 'period-k orbits', and where the branch starts."""
    what = "equilibria" if cf.branch == "equilibria" else f"period-{cf.crossings} orbits"
    if "from_crossings" in cf.group:   # a doubled branch (--switch-pd, --cascade)
        depth = f", depth {int(cf.group['depth'])}" if "depth" in cf.group else ""
        return (f"{what}, doubled at PD {_param_label(cf.param)} = {cf.p[0]:.6g} "
                f"(from period {int(cf.group['from_crossings'])}{depth})")
    return f"{what} from {_param_label(cf.param)} = {cf.p[0]:.6g}"


def _param_label(name: str) -> str:
    return "V\u2080" if name == "v0" else name


def runs(stable: np.ndarray) -> list:
    """(start, stop, stable) of the maximal runs of equal stability; each run
    but the last reaches to the next run's first point, so that the drawn
    pieces join (the change lies between two points)."""
    out, i, n = [], 0, len(stable)
    while i < n:
        j = i
        while j + 1 < n and stable[j + 1] == stable[i]:
            j += 1
        out.append((i, min(j + 2, n), bool(stable[i])))
        i = j + 1
    return out


def continuation_figure(branches, sf=None, var: str = "X1", title: str = "") -> Figure:
    """One panel: each branch's var against its parameter, over the section
    points of the bifurcation file sf (a sectionio.SectionFile) if given."""
    fig = Figure(figsize=(10, 6), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    if sf is not None and sf.sets:
        j = sf.col(var)
        xs = np.concatenate([np.full(s.kept, s.v0) for s in sf.sets])
        ys = np.concatenate([s.y[:, j] for s in sf.sets])
        ax.plot(xs, ys, ".", ms=DOT_SIZE, color="0.35", lw=0,
                label=f"Fig. 5 sweep: section points ({len(sf.sets)} values)")
    colors = distinct_colors(len(branches))
    shown_types = set()
    for cf, color in zip(branches, colors):
        j = cf.col(var)
        first = True
        for a, b, stable in runs(cf.stable):
            ax.plot(cf.p[a:b], cf.x[a:b, j], "-" if stable else "--", color=color,
                    lw=1.6 if stable else 1.1,
                    label=branch_label(cf) if first else None)
            first = False
        for pt in cf.points:
            marker, short = MARKERS.get(pt.type, ("*", pt.type))
            ax.plot([pt.value], [pt.x[j]], marker, ms=7, mfc="white", mec=color, mew=1.5,
                    zorder=5, label=None)
            shown_types.add(pt.type)
            ax.annotate(f"{short} {pt.value:.6g}", (pt.value, pt.x[j]), xytext=(6, 6),
                        textcoords="offset points", fontsize="x-small", color=color)
    # the line styles and the markers' meanings, once each
    ax.plot([], [], "-", color="0.2", lw=1.6, label="stable")
    ax.plot([], [], "--", color="0.2", lw=1.1, label="unstable")
    for t in sorted(shown_types):
        marker, short = MARKERS.get(t, ("*", t))
        ax.plot([], [], marker, ms=7, mfc="white", mec="0.2", mew=1.5, lw=0,
                label=f"{short}: {t}")
    params = {cf.param for cf in branches}
    ax.set_xlabel(_param_label(params.pop()) if len(params) == 1 else "parameter")
    ax.set_ylabel(f"{label(var)} (equilibrium, or at the section)")
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.legend(loc="best", fontsize="x-small", frameon=False, markerscale=1.5)
    if title:
        fig.suptitle(title, fontsize="medium")
    return fig
