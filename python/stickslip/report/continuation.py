"""python -m stickslip.report.continuation DIR [--branches SRC] [--bifurcation FIG5.h5] [--transients T.h5] [--coexist B.h5] [--v003 V003.h5]

The continuation scene of the report (issue 17, item 3): Fig. 5's diagram
with the continued branches over it, the table of special points, and the
answers for V0 = 0.005, 0.02 and 0.03, each with its evidence, and the
coexisting attractors at V0 = 0.01712 with their basin fractions.  It is a
command of its own, not a scene of `stickslip reproduce`: the branches
cost ~40-100 s of CPU (bench/continuation.py --stop-at-instability), far
more than the ~20 s a quick reproduction may add, so they are computed
once by the bench and read here.

Inputs:
  SRC/*.h5         the branches (`stickslip continue` files; default
                   data/continuation, the bench's output);
  FIG5.h5          the Fig. 5 sweep underneath (default: the "bifurcation"
                   scene's file of DIR/manifest.json when there is one,
                   else no diagram underneath);
  T.h5             `stickslip basins --random` at V0 = 0.005 with its
                   transients (default data/basins/transients_v0_0.005.h5);
  B.h5             `stickslip basins` over a grid at V0 = 0.01712 (default
                   data/basins/basins_v0_0.01712.h5, left out when it is not
                   there), with, beside it when there, the continued orbit
                   ending at that V0 (orbit_v0_0.02_to_0.01712.h5) and the
                   time-average spectrum from y = 0 (lyapunov_v0_0.01712.h5);
  V003.h5          optional: a `stickslip continue --branch orbit --from
                   0.03` file (the 88-crossing orbit), else the answer says
                   what is known without it.
Writes DIR/continuation.md and DIR/continuation.png (each to a temporary
name, renamed into place); `python -m stickslip.report DIR` includes
DIR/continuation.md in report.md when it is there.

Exit status: 0 success; 2 bad usage or input (the message names the file;
nothing is written); 4 an output could not be written.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from .._h5.atomic import write_text
from ..plot._cli import EXIT_OK, EXIT_OUTPUT, EXIT_USAGE, __version__, run_main

PROG = "python -m stickslip.report.continuation"
ROOT = Path(__file__).resolve().parents[3]
MD_NAME = "continuation.md"
PNG_NAME = "continuation.png"


class InputError(Exception):
    """An input file is missing or unusable; the message names it."""


def _branches(src: Path) -> list:
    """(path, branch) of every file's branch, and after it its doubled
    branches (--switch-pd, --cascade) as (path, branch) with branch.group
    holding from_crossings (and for a cascade parent and depth)."""
    from .._h5.contio import ContFileError, read_continuation_branches
    files = sorted(p for p in src.glob("*.h5") if p.name != "fig5_paper.h5")
    if not files:
        raise InputError(f"{src}: no continuation files (*.h5; run bench/continuation.py)")
    out = []
    for p in files:
        try:
            out.extend((p, b) for b in read_continuation_branches(p))
        except ContFileError as e:
            raise InputError(str(e)) from None
    return out


def _doubled_name(b, i: int) -> str:
    """' doubled I (from branch P)': the row label of a file's doubled branch
    I (its position after the file's own branch)."""
    par = int(b.group.get("parent", 0))
    return f" doubled {i} (from branch {par})"


def _fig5_from_manifest(d: Path):
    try:
        m = json.loads((d / "manifest.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    for s in m.get("scenes", []) if isinstance(m, dict) else []:
        if isinstance(s, dict) and s.get("kind") == "bifurcation" and isinstance(s.get("file"), str):
            return d / s["file"]
    return None


def _modulus(b, i: int) -> float:
    """|mu_1| (orbits) or max Re(lambda) (equilibria) at point i."""
    ev = np.asarray(b.eigenvalues[i])
    return float(np.abs(ev).max()) if b.branch == "periodic" else float(ev.real.max())


def _name(p: Path) -> str:
    return p.stem


def special_table(branches) -> list:
    L = ["| branch | k | points | V0 from | V0 to | end | special points (V0, crossing "
         "eigenvalue or multiplier) |", "|---|---|---|---|---|---|---|"]
    seen = {}
    for p, b in branches:
        sp = "; ".join(f"{q.type} {q.value:.10f} ({q.eigenvalue:.6f})"
                       for q in b.points) or "none"
        i = seen.get(p, -1) + 1
        seen[p] = i
        extra = _doubled_name(b, i) if i else ""
        L.append(f"| `{_name(p)}`{extra} | {b.crossings} | {len(b.p)} | {b.p[0]:.6f} | "
                 f"{b.p[-1]:.6f} | {b.end} | {sp} |")
    return L


def doubled_summary(branches) -> list:
    """A line per doubled branch (`continue --switch-pd` or `--cascade`
    files): where it starts, which way it leaves, its stability there and
    its own special points; nothing when there is none."""
    seen, L = {}, []
    for p, b in branches:
        i = seen.get(p, -1) + 1
        seen[p] = i
        if not i:
            continue
        k0 = int(b.group.get("from_crossings", b.crossings // 2))
        p0 = float(b.group.get("p0", b.p[0]))
        way = "larger" if b.p[-1] > p0 else "smaller"
        st = "stable" if b.stable[0] else "unstable"
        kind = ("supercritical (stable where it leaves)" if b.stable[0] else
                "subcritical (unstable where it leaves)")
        sp = "; ".join(f"{q.type} at V0 = {q.value:.10f}" for q in b.points) or "none"
        L.append(f"- `{_name(p)}`{_doubled_name(b, i)}: {b.crossings} crossings, from the "
                 f"period doubling of the {k0}-crossing branch at V0 = {p0:.10f}, towards "
                 f"{way} V0, {st} at its first point: {kind}; its special points: {sp}; "
                 f"{len(b.p)} points, ended: {b.end}.")
    if not L:
        return []
    return ["#### Doubled branches", "",
            "Branch switching at the period doublings (`stickslip continue --switch-pd` or "
            "`--cascade N`): each doubled branch starts at its parent's period doubling "
            "along the critical eigenvector.", ""] + L + [""]


def answer_0005(path: Path) -> list:
    import h5py
    try:
        with h5py.File(path, "r") as f:
            t = dict(f["transients"].attrs)
            g = f["basins"]
            na, nu = int(g.attrs["n_attractors"]), int(g.attrs["n_unsettled"])
            per = np.atleast_1d(g["attractors/period"][()])
            cpp = np.atleast_1d(g["attractors/crossings_per_period"][()])
            v0 = float(f.attrs["v0"])
    except (OSError, KeyError) as e:
        raise InputError(f"{path}: not a `stickslip basins --random` file with transients "
                         f"({e})") from None
    n = int(t["n"])
    # a coexisting chaotic attractor holding a fraction f of the box keeps
    # each start with probability f: none of n kept gives f < 1 - 0.05^(1/n)
    f95 = 1 - 0.05 ** (1 / n)
    verdict = ("a chaotic saddle, not a coexisting attractor" if na == 1 and nu == 0
               else "not settled: see the file")
    return [
        f"**V0 = {v0:g}: {verdict}.** Evidence: `{path.name}` (`stickslip basins --v0 0.005 "
        f"--random {n} --max-time {t['t_censor']:g}`): all {int(t['n_settled'])} of {n} random "
        f"starts (X1(0), X2(0) in [-0.05, 0.05]) settle on {na} attractor, the "
        f"{int(cpp[0])}-crossing cycle of period {per[0]:.4f}, none is still chaotic at "
        f"{t['t_censor']:g} (so a coexisting chaotic attractor holds less than "
        f"{100 * f95:.0f} % of the box, 95 %). The transient lengths are exponential: "
        f"escape rate {t['rate']:.3g} +- {t['rate_stderr']:.2g} per tau, mean lifetime "
        f"{t['mle_mean']:.3g} +- {t['mle_mean_stderr']:.2g} (median {t['median']:.3g}), "
        f"sqrt(n) KS = {t['ks_sqrt_n']:.2f} against Kolmogorov's 5 % value 1.36: starts leave "
        "a chaotic saddle at a constant rate. A saddle is unstable, so continuation of stable "
        "orbits does not see it; the cycle it leaves for is the attractor.", ""]


COEXIST_DEFAULT = ROOT / "data/basins/basins_v0_0.01712.h5"
COEXIST_ORBIT = "orbit_v0_0.02_to_0.01712.h5"
COEXIST_LYAP = "lyapunov_v0_0.01712.h5"


def _basins_summary(path: Path) -> dict:
    """What the coexistence answer cites of a `stickslip basins` grid file."""
    import h5py
    from .._h5.h5read import text
    try:
        with h5py.File(path, "r") as f:
            g = f["basins"]
            a = {k: text(v) for k, v in g.attrs.items()}
            at = g["attractors"]
            label = g["label"][()]
            unset = label == -1
            ret = g["t_end"][()][unset] / np.maximum(g["crossings"][()][unset], 1)
            ts = g["t_settle"][()][label >= 0]
            atts = [{"kind": int(at["kind"][i]), "k": int(at["crossings_per_period"][i]),
                     "period": float(at["period"][i]), "point": at["point"][i],
                     "count": int(at["count"][i])} for i in range(int(a["n_attractors"]))]
            return {"v0": float(f.attrs["v0"]), "a": a, "n": label.size, "atts": atts,
                    "y0": np.asarray(f.attrs["y0"], dtype=float),
                    "n_unsettled": int(unset.sum()), "n_failed": int((label == -2).sum()),
                    "unsettled_return": float(np.median(ret)) if ret.size else float("nan"),
                    "last_settled": float(ts.max()) if ts.size else float("nan")}
    except (OSError, KeyError, ValueError) as e:
        raise InputError(f"{path}: not a `stickslip basins` grid file ({e})") from None


def answer_coexist(path: Path) -> list:
    """V0 = 0.01712: which attractors share the slice and their basin
    fractions, each attractor tied to what else is known of it: the
    continued orbit at that V0 (its period and multipliers) and the
    time-average spectrum of the motion from y = 0."""
    b = _basins_summary(path)
    a, n, v0 = b["a"], b["n"], b["v0"]
    orbit = None
    op = path.parent / COEXIST_ORBIT
    if op.exists():
        from .._h5.contio import ContFileError, read_continuation_file
        try:
            o = read_continuation_file(op)
        except ContFileError as e:
            raise InputError(str(e)) from None
        if o.branch == "periodic" and o.p[-1] == v0:
            orbit = o
    parts, names = [], []
    for i, t in enumerate(b["atts"]):
        frac = t["count"] / n
        if t["kind"] != 1:
            parts.append(f"attractor {i}, an equilibrium, {100 * frac:.1f} % of the starts")
            names.append(f"an equilibrium ({100 * frac:.1f} % of the starts)")
            continue
        cr = "crossing" if t["k"] == 1 else "crossings"
        names.append(f"a cycle of {t['k']} {cr} ({100 * frac:.1f} %)")
        desc = (f"attractor {i}, a cycle of {t['k']} {cr} and period {t['period']:.6g}, "
                f"{t['count']} of {n} starts ({100 * frac:.1f} %)")
        if orbit is not None:
            T, x = float(orbit.period[-1]), orbit.x[-1]
            ev = np.asarray(orbit.eigenvalues[-1])
            lead = ev[int(np.argmax(np.abs(ev)))]
            turn = abs(math.degrees(math.atan2(lead.imag, lead.real)))
            m = t["period"] / T
            d = float(np.max(np.abs(t["point"] - x)) / np.max(np.abs(x)))
            # the same orbit by basins' own criterion of the same attractor:
            # period and point within match_tol (relative)
            mt = float(a["match_tol"])
            if round(m) >= 1 and abs(t["period"] - round(m) * T) <= mt * t["period"] \
                    and d <= mt:
                desc += (f": the continued period-1 orbit (`{op.name}`: T = {T:.6f}, "
                         f"|mu_1| = {abs(lead):.5f} at V0 = {v0:g}; the period is "
                         f"{round(m)} T, the section point within {d:.1g} of the orbit's, "
                         "relative)")
                if round(m) > 1:   # a file of a build before basins' period check
                    desc += (". It shows as " + str(t["k"]) + " crossings because its "
                             f"slowest multipliers turn by {turn:.1f} degrees a return, so "
                             f"{round(m)} returns ({round(m) * turn:.1f} degrees, "
                             f"{(round(m) * turn + 180) % 360 - 180:+.1f} from whole turns) "
                             "come back within the settling tolerance before one does")
                names[-1] = f"the stable period-1 orbit ({100 * frac:.1f} % of the starts)"
        parts.append(desc)
    nu = b["n_unsettled"]
    unsettled_name = ""
    from .._h5.state import NAMES
    axes = {NAMES.index(a["x_variable"]), NAMES.index(a["y_variable"])}
    rest = [i for i in range(len(b["y0"])) if i not in axes]
    base = "the others at " + ", ".join(f"{NAMES[i]} = {b['y0'][i]:g}" for i in rest)
    if orbit is not None:
        x = orbit.x[-1]
        db = float(np.max(np.abs(b["y0"][rest] - x[rest])) / np.max(np.abs(x)))
        if db <= float(a["match_tol"]):
            base = f"the other components at the continued orbit's section point (within {db:.0e})"
    L = [f"{a['x_variable']}(0) in [{a['x_from']:g}, {a['x_to']:g}], {a['y_variable']}(0) in "
         f"[{a['y_from']:g}, {a['y_to']:g}], {base}; tol {a['tol']:g}, max_time "
         f"{a['max_time']:g}): " + "; ".join(parts) + "."]
    if nu:
        L[0] += (f" {nu} starts ({100 * nu / n:.1f} %) are not a cycle by {a['max_time']:g}, "
                 f"though every settled start did so by {b['last_settled']:.3g} (none later: "
                 "not a slower transient); their motion crosses the section every "
                 f"{b['unsettled_return']:.2f} tau (median over them)")
        unsettled_name = f"a motion that is not a cycle by {a['max_time']:g}"
        if orbit is not None:
            L[0] += f", not the orbit's {float(orbit.period[-1]):.2f}: another attractor"
        lp = path.parent / COEXIST_LYAP
        if lp.exists():
            import h5py
            from .._h5.h5read import text
            try:
                with h5py.File(lp, "r") as f:
                    g = f["lyapunov"]
                    ex, se, zb = g["exponents"][()], g["stderr"][()], g["zero_band"][()]
                    y0 = np.asarray(g.attrs.get("y0", np.zeros(8)), dtype=float)
                    cls = text(g.attrs["classification"])
                    tt, t0 = float(g.attrs["t_end"]), float(g.attrs["t_start"])
            except (OSError, KeyError) as e:
                raise InputError(f"{lp}: not a `stickslip lyapunov` file ({e})") from None
            shown = ", ".join(f"{ex[i]:.2g} +- {se[i]:.1g} (zero band {zb[i]:.1g})"
                              for i in range(len(ex)))
            where = ("y = 0, where Fig. 5's sweep starts" if not np.any(y0)
                     else "y0 = " + ",".join(f"{v:g}" for v in y0))
            L[0] += (f". From {where} (`{lp.name}`, window [{t0:g}, {tt:g}]): lambda = "
                     f"{shown}, classified {cls}")
            if cls.startswith("quasi-periodic"):
                unsettled_name = "a quasi-periodic motion on a torus"
                L[0] += (": a motion on an invariant torus (zero exponents: the flow's and "
                         "the torus'), which never repeats, so the settling test cannot call "
                         "it a cycle")
        L[0] += "."
        names.append(f"{unsettled_name} ({100 * nu / n:.1f} %)")
    if b["n_failed"]:
        L[0] += f" {b['n_failed']} starts failed (label -2)."
    # "attractors" only when the unsettled motion is one by its own evidence
    # (its spectrum); starts not settled may else be a long transient
    sure = not nu or not unsettled_name.startswith("a motion that is not")
    head = (f"**V0 = {v0:g}: " + (f"coexisting attractors, {' and '.join(names)}" if
                                  len(names) > 1 and sure else
                                  f"the starts end on {' and '.join(names)}") + ".** ")
    L[0] = (head + f"`{path.name}` (`stickslip basins --v0 {v0:g} --nx {a['nx']} --ny "
            f"{a['ny']}`, " + L[0])
    return L + [""]


def answer_002(branches) -> list:
    down = [(p, b) for p, b in branches if b.branch == "periodic" and b.p[0] == 0.02
            and b.p[-1] < 0.02]
    if not down:
        return ["**V0 = 0.02:** no branch from 0.02 downwards among the files.", ""]
    p, b = down[0]
    mu0 = _modulus(b, 0)
    ns = [q for q in b.points if q.type == "Neimark-Sacker"]
    L = [f"**V0 = 0.02: the period-1 orbit (k = {b.crossings}, T = {b.period[0]:.4f}) is "
         f"stable with |mu_1| = {mu0:.4f} per return**"]
    if ns:
        q = ns[0]
        dist = 0.02 - q.value
        slope = (1 - mu0) / dist
        ev = q.eigenvalue
        efold = 1 / -math.log(mu0)
        L[0] += (f", and the branch `{_name(p)}` reaches its Neimark-Sacker point only at "
                 f"V0 = {q.value:.10f}, {dist:.5f} ({100 * dist / 0.02:.0f} % of V0) below it "
                 f"(multiplier {ev:.6f}, arg {math.degrees(math.atan2(ev.imag, ev.real)):.1f} "
                 f"degrees). So |mu_1| = {mu0:.4f} is weak damping, not a bifurcation close "
                 f"by: |mu_1| grows to 1 by {slope:.2f} per unit of V0 it decreases (nearly "
                 f"linearly, table below), and a perturbation of the orbit at 0.02 decays by "
                 f"e only in {efold:.0f} returns ({efold * b.period[0]:.0f} tau), "
                 f"{'a complex pair' if abs(b.eigenvalues[0][0].imag) > 0 else 'a real multiplier'}"
                 ": the approach to the orbit is that slow. Below the "
                 "NS point the orbit is unstable and the motion leaves it for an invariant "
                 "torus or another attractor (the branch alone does not say which).")
    L += ["", "| V0 | \\|mu_1\\| | stable |", "|---|---|---|"]
    idx = sorted(set(range(0, len(b.p), max(1, len(b.p) // 6))) | {len(b.p) - 1})
    for i in idx:
        L.append(f"| {b.p[i]:.6f} | {_modulus(b, i):.6f} | {'yes' if b.stable[i] else 'no'} |")
    return L + [""]


def answer_003(v003) -> list:
    if v003 is None:
        return ["**V0 = 0.03: not measured here** (no `--v003` file): the orbit is an "
                "88-crossing cycle of period 1954.43 (docs/table1.md); each corrector "
                "iteration integrates the map and its 8 x 8 monodromy over the whole period.",
                ""]
    b = v003
    L = [f"**V0 = 0.03: the attractor search finds the {b.crossings}-crossing orbit "
         f"(T = {b.period[0]:.2f}, |mu_1| = {_modulus(b, 0):.4f}); the branch has "
         f"{len(b.p)} points from {b.p[0]:.6f} to {b.p[-1]:.6f} and ended: {b.end}"]
    mu = np.array([_modulus(b, i) for i in range(len(b.p))])
    if len(mu) > 1:
        j = int(np.argmax(np.abs(np.diff(mu))))
        L[0] += (f"; so continuation can follow it. But |mu_1| changes from {mu[j]:.4f} to "
                 f"{mu[j + 1]:.4f} in one step of dV0 = {abs(b.p[j + 1] - b.p[j]):.2g}: "
                 "a jump that an independent solve at that V0 (`lyapunov --attractor auto`) "
                 "must confirm before the branch's multipliers are trusted")
    msg = str(b.group.get("end_message", ""))
    if b.end == "failure" and msg:
        L[0] += f" ({msg})"
    cpu = float(b.attrs.get("cpu_seconds", float("nan")))
    if math.isfinite(cpu) and len(b.p) > 0:
        L[0] += (f"; {cpu:.0f} s CPU for {len(b.p)} points ({cpu / len(b.p):.0f} s a point, "
                 "the search included).")
    else:
        L[0] += "."
    return L + [""]


def render(d: Path, branches, sf, trans: Path, v003, coexist: Path = None) -> str:
    L = ["### continuation: Fig. 5 with the continued branches", "",
         f"![Fig. 5 with the branches]({PNG_NAME})", "",
         "The equilibrium branch and the periodic branches of the orbits the attractor search "
         "finds at V0 = 0.015, 0.02, 0.025 and 0.032 (`stickslip continue`, pseudo-arclength "
         "continuation, bench/continuation.py), each continued until it ends or loses "
         "stability; " + ("over the Fig. 5 sweep's section points." if sf is not None else
                          "no Fig. 5 sweep underneath (none given)."), "",
         "#### Special points", ""]
    L += special_table(branches) + [""]
    L += doubled_summary(branches)
    L += ["#### Answers", ""]
    L += answer_0005(trans)
    L += answer_002(branches)
    if coexist is not None:
        L += answer_coexist(coexist)
    L += answer_003(v003)
    # the figure last: a bad input above leaves nothing written
    from ..plot.contplot import continuation_figure
    from ..plot.plotting import save_png
    fig = continuation_figure([b for _, b in branches], sf, "X1",
                              "Fig. 5 with the continued branches (stable solid, unstable "
                              "dashed)")
    save_png(fig, d / PNG_NAME)
    return "\n".join(L).rstrip() + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog=PROG, description="Write DIR/continuation.md and DIR/continuation.png: Fig. 5 "
        "with the continued branches, the special points, and the answers for V0 = 0.005, "
        "0.02 and 0.03.",
        epilog="Exit status: 0 success, 2 bad usage or input (nothing written), 4 output error.")
    ap.add_argument("dir", metavar="DIR", help="the report directory")
    ap.add_argument("--branches", metavar="SRC", default=str(ROOT / "data/continuation"),
                    help="directory of `stickslip continue` files (default data/continuation)")
    ap.add_argument("--bifurcation", metavar="FIG5.h5",
                    help="a `stickslip bifurcation` file underneath (default: the manifest's)")
    ap.add_argument("--transients", metavar="T.h5",
                    default=str(ROOT / "data/basins/transients_v0_0.005.h5"),
                    help="`stickslip basins --random` at V0 = 0.005")
    ap.add_argument("--coexist", metavar="B.h5",
                    help="`stickslip basins` at V0 = 0.01712 (default "
                    "data/basins/basins_v0_0.01712.h5 when it is there)")
    ap.add_argument("--v003", metavar="V003.h5",
                    help="a `stickslip continue --branch orbit --from 0.03` file")
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    a = ap.parse_args(argv)
    d = Path(a.dir)
    if not d.is_dir():
        print(f"{PROG}: {d}: not a directory", file=sys.stderr)
        return EXIT_USAGE
    try:
        from .._h5.contio import ContFileError, read_continuation_file
        branches = _branches(Path(a.branches))
        sf = None
        fig5 = Path(a.bifurcation) if a.bifurcation else _fig5_from_manifest(d)
        if fig5 is not None:
            from ..plot._cli import read_sections
            sf = read_sections(PROG, fig5, want="bifurcation")
            if sf is None:
                return EXIT_USAGE
        v003 = None
        if a.v003:
            try:
                v003 = read_continuation_file(Path(a.v003))
            except ContFileError as e:
                raise InputError(str(e)) from None
        coexist = Path(a.coexist) if a.coexist else COEXIST_DEFAULT
        if not a.coexist and not coexist.exists():
            coexist = None
        text = render(d, branches, sf, Path(a.transients), v003, coexist)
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
