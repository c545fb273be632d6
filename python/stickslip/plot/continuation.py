"""python -m stickslip.plot.continuation BRANCH.h5 [BRANCH2.h5 ...] [--bifurcation FIG5.h5] [-o OUT.png] [--var X1]

Branches of `stickslip continue` in one figure: the coordinate --var (the
equilibrium's, or the orbit's point on the section V1 = 0 rising) against
the continued parameter, stable parts solid and unstable parts dashed, the
special points (fold LP, Hopf H, period doubling PD, Neimark-Sacker NS,
branch point BP) marked and labelled with their value; with --bifurcation,
over the section points of a `stickslip bifurcation` file (the Fig. 5
diagram).  A file of `continue --switch-pd` adds its doubled branch
(/continuation_doubled) as a branch of its own, one of `continue --cascade N` every
branch of the cascade.  Without -o the figure goes next to the first file as
FILE.png.

Exit status: 0 success, 2 bad usage or input (the message names the file),
4 the output could not be written.  The figure is written whole or not at
all; the format is the output's extension (.png, .pdf or .svg; another is
refused, exit 2, before anything is drawn); --dpi N, --size W,H as the
other plots.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .._h5.state import NAMES
from ._cli import (EXIT_USAGE, add_common, output_refused, read_sections, run_main,
                   write_figure, EPILOG, FORMATS)

PROG = "python -m stickslip.plot.continuation"


def _parser():
    import argparse

    ap = argparse.ArgumentParser(
        prog=PROG, epilog=EPILOG,
        description="Draw branches of `stickslip continue` files (HDF5): stable solid, "
                    "unstable dashed, the special points marked, over a Fig. 5 diagram.")
    ap.add_argument("files", metavar="BRANCH.h5", nargs="+",
                    help="files written by `stickslip continue` (or Continuation.save)")
    ap.add_argument("--bifurcation", metavar="FIG5.h5",
                    help="a `stickslip bifurcation` file whose section points go underneath")
    ap.add_argument("-o", "--output", metavar="OUT.png",
                    help="the figure to write (default: the first BRANCH.png); the "
                         "extension says the format: " + ", ".join(FORMATS))
    ap.add_argument("--var", choices=NAMES, default="X1", metavar="VAR",
                    help=f"the coordinate to plot ({' '.join(NAMES)}; default X1)")
    return add_common(ap, "the figure's title (default: the branches and their ends)")


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from .._h5.contio import ContFileError, read_continuation_branches
    from .contplot import continuation_figure

    srcs = [Path(f) for f in args.files]
    out = Path(args.output) if args.output else srcs[0].with_suffix(".png")
    inputs = srcs + ([Path(args.bifurcation)] if args.bifurcation else [])
    if any(output_refused(PROG, s, out) for s in inputs):
        return EXIT_USAGE
    branches = []
    for s in srcs:
        try:
            branches.extend(read_continuation_branches(s))   # and doubled branches
        except ContFileError as e:
            print(f"{PROG}: {e}", file=sys.stderr)
            return EXIT_USAGE
    params = sorted({b.param for b in branches})
    if len(params) > 1:
        print(f"{PROG}: the branches continue different parameters ({', '.join(params)}): "
              "one figure has one axis", file=sys.stderr)
        return EXIT_USAGE
    sf = None
    if args.bifurcation:
        sf = read_sections(PROG, Path(args.bifurcation), want="bifurcation")
        if sf is None:
            return EXIT_USAGE
        swept = str(sf.attrs.get("swept_parameter", "v0"))
        if swept != params[0]:
            print(f"{PROG}: {args.bifurcation}: the sweep is over {swept}, the branches over "
                  f"{params[0]}", file=sys.stderr)
            return EXIT_USAGE
    title = args.title or "; ".join(
        f"{b.branch} ({len(b.p)} points, {len(b.points)} special, end: {b.end})"
        for b in branches)
    return write_figure(PROG, continuation_figure(branches, sf, args.var, title), out,
                        dpi=args.dpi, size=args.size)


if __name__ == "__main__":
    run_main(main)
