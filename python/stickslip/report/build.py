"""python -m stickslip.report DIR: the reproduction report.

Reads DIR/manifest.json (written by `stickslip reproduce`):

  {"stickslip_version": ..., "scale": ..., "command_line": ..., "method": ...,
   "settings": ..., "scenes": [{"id": ..., "kind": "trajectory" (default),
   "figure": ..., "v0": ..., "file": ..., "windows": [[t0, t1], ...],
   "paper_claim": "irregular" | "periodic" | "fixed point",
   "paper_text": ...}, ...]}

and writes DIR/report.md plus the figures of each scene (for trajectory
scenes DIR/<id>_<t0>_<t1>.png).  The report opens with a one-screen summary
in three categories (scenes.REPRODUCES, MISPRINT, UNEXPLAINED): what
reproduces, what differs where the paper apparently misprinted (the reason
given; data/table1.md lists the printed oddities), and what differs
unexplained; then the run's settings and a table of the scenes.  Where the
Table 1 scene found an exact attractor (exact.py), its class is the row's
class in every scene that classifies that V0.  Scenes of kind "bifurcation" (Fig. 5) and
"sections" (the sections at Table 1's V0, with "paper_claims") are described
in scenes_bifurcation.py.  Every output is written to a temporary name
in DIR and renamed into place, so none is ever half-written.  When
DIR/continuation.md is there (`python -m stickslip.report.continuation DIR`:
Fig. 5 with the continued branches, the special points, the answers for
V0 = 0.005, 0.02, 0.03), it is appended after the scenes, and so is
DIR/nonsmooth.md (`python -m stickslip.report.nonsmooth DIR`: the smooth
model at eps = 1e-3 .. 1e-6 against its limit).

Exit status: 0 success; 2 bad usage or input (no DIR, no or malformed
manifest: nothing is written; a scene's data file missing or unusable: the
report is still written, with the scene marked, and the message names the
file); 4 an output could not be written.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .._h5.atomic import write_text
from ..plot._cli import EXIT_OK, EXIT_OUTPUT, EXIT_USAGE, __version__, run_main
from . import classify as cl
from .scenes import (CATEGORIES, DEFAULT_KIND, ID_PATTERN, KINDS, MISPRINT, REPRODUCES,
                     UNEXPLAINED, Context, ManifestError, OutputError, SceneResult, fmt)

PROG = "python -m stickslip.report"
HEADER_FIELDS = (("stickslip version", "stickslip_version"), ("scale", "scale"),
                 ("command line", "command_line"), ("method", "method"),
                 ("settings", "settings"))


def load_manifest(d: Path) -> dict:
    """Read and check DIR/manifest.json; raises ManifestError naming the problem."""
    p = d / "manifest.json"
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ManifestError(f"{p}: no such file (is {d} a `stickslip reproduce` "
                            "output directory?)") from None
    except OSError as e:
        raise ManifestError(f"{p}: cannot read ({e.strerror or e})") from None
    try:
        m = json.loads(text)
    except json.JSONDecodeError as e:
        raise ManifestError(f"{p}: not valid JSON: {e}") from None
    if not isinstance(m, dict):
        raise ManifestError(f"{p}: the top level must be an object")
    scenes = m.get("scenes")
    if not isinstance(scenes, list):
        raise ManifestError(f"{p}: \"scenes\" must be a list")
    seen = set()
    for i, s in enumerate(scenes):
        where = f"{p}: scenes[{i}]"
        if not isinstance(s, dict):
            raise ManifestError(f"{where}: must be an object")
        sid = s.get("id")
        if not isinstance(sid, str) or not ID_PATTERN.match(sid):
            raise ManifestError(f"{where}: \"id\" must be a string of letters, digits, "
                                f"'.', '_' or '-' (it names files), not {sid!r}")
        if sid in seen:
            raise ManifestError(f"{where}: id {sid!r} appears twice")
        seen.add(sid)
        kind = s.get("kind", DEFAULT_KIND)
        if not isinstance(kind, str):
            raise ManifestError(f"{where} ({sid}): \"kind\" must be a string, not {kind!r}")
        if kind in KINDS:
            KINDS[kind].validate(s, f"{where} ({sid})")
    return m


def _code(s) -> str:
    s = str(s)
    return f"`` {s} ``" if "`" in s else f"`{s}`"


def _method_text() -> list:
    return [
        "## How the motion is classified",
        "",
        "Per window, in this order (the rule and the reasons for each threshold are in "
        "`python/stickslip/report/classify.py`):",
        "",
        f"1. **fixed point**: the state's spread in the last of {cl.N_BLOCKS} blocks of the "
        f"window is at most {cl.FIXED_POINT_TAIL_RATIO:g} of the motion scale (per component, "
        "the worst one; the scale is the component's spread over the whole trajectory file, "
        f"transient included) and it shrinks through the last {cl.SHRINK_BLOCKS} blocks; or "
        f"the state is at rest (spread <= {cl.REST_REL:g} of its size) over the whole window;",
        f"2. **transient**: the block spreads fall through all {cl.N_BLOCKS} blocks, to at most "
        f"{cl.TRANSIENT_DECAY_RATIO:g} of the first, but not far enough for 1: not settled;",
        "3. **periodic (period k)**: the section s[n] = X1 at the upward zero crossings of V1 "
        "(the paper's section V1 = 0 rising), interpolated linearly between samples, satisfies "
        f"max abs(s[n+k] - s[n]) <= tol_period for the smallest k <= {cl.MAX_PERIOD} with at "
        f"least {cl.MIN_REPEATS} repeats in the window. tol_sample = 2 x the largest "
        "interpolation-error bound of a section point ((h^2/8 max|x''| plus the crossing-time "
        f"error) x {cl.SAMPLING_SAFETY:g}, as x'' is estimated from the samples) + "
        f"{cl.NOISE_REL:g} of max|X1| for the solver; tol_period = max(tol_sample, "
        f"{cl.PERIODIC_REL_TOL:g} x spread of X1). Within tol_sample the orbit is *settled*; "
        "between the two it repeats to 0.1 % of its size but is still converging, and the "
        "report says so;",
        "4. otherwise **quasi-periodic or irregular** (the rule does not separate the two; "
        "that takes Lyapunov exponents).",
        "",
        "A scene agrees with the paper when its latest window is of the claimed class "
        "(\"irregular\" = class 4).",
        "",
    ]


def findings(r) -> list:
    """The scene's [(category, text)] for the summary: its own findings, or
    one derived from its agreement (none when it is not assessed)."""
    if r.findings:
        return list(r.findings)
    if r.agree is None:
        return []
    where = r.figure + (f", V0 = {fmt(r.v0, 6)}" if r.v0 is not None else "")
    if r.agree:
        return [(REPRODUCES, f"{where}: {r.paper}; measured {r.measured}")]
    return [(UNEXPLAINED, f"{where}: the paper says {r.paper}; we measured {r.measured}")]


def summary_lines(m: dict, results: list, skipped: list) -> list:
    """The report's first screen: what reproduces, what differs where the paper
    apparently misprinted (with the reason), and what differs unexplained."""
    by = {c: [] for c in CATEGORIES}
    for r in results:
        for cat, t in findings(r):
            by[cat].append(t)
    n = {c: len(v) for c, v in by.items()}
    L = ["## Summary", ""]
    L.append(f"Scale {_code(m.get('scale', '?'))}. **{n[REPRODUCES]} reproduce, "
             f"{n[MISPRINT]} differ where the paper apparently misprinted, "
             f"{n[UNEXPLAINED]} differ unexplained.** Where an exact attractor is found "
             "(`lyapunov --attractor auto`: a stable fixed point or periodic orbit), its class "
             "is the row's class.")
    L.append("")
    titles = {REPRODUCES: "Reproduces", MISPRINT: "Differs: the paper's apparent misprint "
              "(reason)", UNEXPLAINED: "Differs: unexplained"}
    for c in CATEGORIES:
        L.append(f"**{titles[c]}** ({n[c]}){':' if by[c] else ': none.'}")
        L += [f"- {t}" for t in by[c]]
        L.append("")
    extra = [f"**Not measured:** `{r.id}`: {r.error}" for r in results if r.error]
    extra += [f"**Not assessed:** `{sid}` has kind \"{kind}\", which this report does not "
              f"know (it knows: {', '.join(sorted(KINDS))}); skipped." for sid, kind in skipped]
    if extra:
        L += extra + [""]
    return L


def build_report(m: dict, results: list, skipped: list, extra: str = "") -> str:
    """extra: Markdown appended after the scenes (DIR/continuation.md, from
    `python -m stickslip.report.continuation DIR`, and DIR/nonsmooth.md)."""
    L = ["# stickslip: reproduction of Grzelczyk, Awrejcewicz & Kudra, figures and claims", ""]
    L += summary_lines(m, results, skipped)
    L += ["## Run", ""]
    L += ["| | |", "|---|---|"]
    for label, key in HEADER_FIELDS:
        v = m.get(key)
        L.append(f"| {label} | {_code(v) if v is not None else '(not given)'} |")
    L.append(f"| report by | `stickslip.report` {__version__} |")
    L.append("")

    L += ["## Scenes at a glance", ""]
    L += ["| scene | figure | V0 | paper | measured | agree |", "|---|---|---|---|---|---|"]
    for r in results:
        cats = {c for c, _ in findings(r)}
        if r.agree is None and not cats:
            agree = "n/a"
        elif UNEXPLAINED in cats or r.agree is False:
            agree = "**NO**"
        elif MISPRINT in cats:
            agree = "yes, but for the paper's apparent misprints"
        else:
            agree = "yes"
        L.append(f"| `{r.id}` | {r.figure} | {fmt(r.v0, 6) if r.v0 is not None else ''} | "
                 f"{r.paper} | {r.measured.replace('|', '/')} | {agree} |")
    assessed = [r for r in results if r.agree is not None]
    L.append("")
    L.append(f"{sum(bool(r.agree) for r in assessed)} of {len(assessed)} assessed scenes agree "
             "with the paper (a scene whose only differences are the paper's apparent misprints "
             "agrees).")
    for r in assessed:
        if not r.agree:
            L.append(f"**Disagreement:** `{r.id}` ({r.figure}): the paper says {r.paper}, "
                     f"we measured {r.measured}.")
    L.append("")
    L += _method_text()
    L += ["## Scenes", ""]
    for r in results:
        L += r.lines
    if extra:
        L += extra.rstrip().splitlines() + [""]
    return "\n".join(L).rstrip() + "\n"


def run(d: Path) -> int:
    m = load_manifest(d)
    ctx = Context(dir=d, manifest=m)
    results, skipped, status = [], [], EXIT_OK
    for s in m["scenes"]:
        kind = s.get("kind", DEFAULT_KIND)
        if kind not in KINDS:
            skipped.append((s["id"], kind))
            results.append(SceneResult(id=s["id"], kind=kind, figure=s.get("figure", ""),
                                       v0=s.get("v0"), paper=s.get("paper_claim", ""),
                                       measured=f"not assessed (unknown kind \"{kind}\")"))
            continue
        r = KINDS[kind].run(s, ctx)
        if r.error:
            print(f"{PROG}: scene {r.id}: {r.error}", file=sys.stderr)
            status = EXIT_USAGE
        results.append(r)
    target = d / "report.md"
    extra = ""
    # python -m stickslip.report.continuation DIR, python -m stickslip.report.nonsmooth DIR
    for name in ("continuation.md", "nonsmooth.md"):
        cont = d / name
        if not cont.is_file():
            continue
        try:
            extra += ("\n" if extra else "") + cont.read_text(encoding="utf-8")
        except OSError as e:
            print(f"{PROG}: {cont}: cannot read ({e.strerror or e}); not included",
                  file=sys.stderr)
            status = EXIT_USAGE
    try:
        write_text(target, build_report(m, results, skipped, extra))
    except OSError as e:
        raise OutputError(f"{target}: cannot write ({e.strerror or e})") from None
    return status


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog=PROG,
        description="Write DIR/report.md and the scenes' figures from DIR/manifest.json "
                    "(the output of `stickslip reproduce`): per scene the paper's claim, the "
                    "measured class of the motion with the numbers behind it, and whether "
                    "they agree.",
        epilog="Exit status: 0 success, 2 bad usage or input (the message names it; a scene "
               "whose data file is unusable is marked in the report), 4 output error.")
    ap.add_argument("dir", metavar="DIR", help="directory holding manifest.json and the data")
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    args = ap.parse_args(argv)
    d = Path(args.dir)
    if not d.is_dir():
        print(f"{PROG}: {d}: not a directory", file=sys.stderr)
        return EXIT_USAGE
    try:
        return run(d)
    except ManifestError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return EXIT_USAGE
    except OutputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return EXIT_OUTPUT
    except OSError as e:
        print(f"{PROG}: {getattr(e, 'filename', None) or d}: cannot write "
              f"({e.strerror or e})", file=sys.stderr)
        return EXIT_OUTPUT


if __name__ == "__main__":
    run_main(main)
