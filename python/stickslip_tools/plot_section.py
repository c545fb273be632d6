"""python -m stickslip_tools.plot_section FILE.h5 [-o OUT.png] [--classify]

The Poincare-section points of a `stickslip section` file (one V0), or of
every V0 of a `stickslip bifurcation` file, in the (X1, X2) and (X1, V2)
projections, coloured by time order.  Without -o the figure goes next to the
file as FILE_section.png; a bifurcation file with more than 12 values gives
one PNG per 12 (OUT_1.png, OUT_2.png, ...).  --classify also prints the class
of each section (section_classify.py) and the numbers behind it.

Exit status: 0 success, 2 bad usage or input (the message names the file), 4
an output could not be written.  Each PNG is written to a temporary name and
renamed, so it is never half-written.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from . import EXIT_OK, EXIT_OUTPUT, EXIT_USAGE, __version__

PROG = "python -m stickslip_tools.plot_section"


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog=PROG,
        description="Draw the Poincare-section points of a `stickslip section` or "
                    "`stickslip bifurcation` file (HDF5) in the (X1, X2) and (X1, V2) "
                    "projections.",
        epilog="Exit status: 0 success, 2 bad usage or input, 4 output error.")
    ap.add_argument("file", metavar="FILE.h5",
                    help="a file written by `stickslip section` or `stickslip bifurcation`")
    ap.add_argument("-o", "--output", metavar="OUT.png",
                    help="the PNG to write (default: FILE_section.png next to FILE.h5)")
    ap.add_argument("--title", help="the figure's title (default: the method and settings)")
    ap.add_argument("--classify", action="store_true",
                    help="also print the class of each section")
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    return ap


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from .bifplot import section_pages, sections_figure
    from .plotting import save_png
    from .section_classify import classify_set
    from .sectionio import SectionFileError, read_section_file

    src = Path(args.file)
    try:
        sf = read_section_file(src)
    except SectionFileError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return EXIT_USAGE
    if not sf.sets:
        print(f"{PROG}: {src}: the file holds no value of V0", file=sys.stderr)
        return EXIT_USAGE
    out = Path(args.output) if args.output else src.with_name(src.stem + "_section.png")
    pages = section_pages(sf.sets)
    targets = [out] if len(pages) == 1 else \
        [out.with_name(f"{out.stem}_{p}{out.suffix or '.png'}") for p in range(1, len(pages) + 1)]
    if any(t.resolve() == src.resolve() for t in targets):
        print(f"{PROG}: {out}: the output would overwrite the input", file=sys.stderr)
        return EXIT_USAGE
    classes = [classify_set(s, sf) for s in sf.sets]
    if args.classify:
        for s, c in zip(sf.sets, classes):
            print(f"V0 = {s.v0:.6g}: {c.label}  [{s.status}, {s.kept} points]  {c.evidence}")
            for n in c.notes:
                print(f"  note: {n}")
    labels = {s.v0: c.label for s, c in zip(sf.sets, classes)}
    title = args.title or (f"section {sf.group.get('variable', 'V1')} = 0 "
                           f"({sf.group.get('direction', 'rising')}),   {sf.method} "
                           f"({sf.settings()}),   colour = time order (dark first)")
    for page, target in zip(pages, targets):
        try:
            save_png(sections_figure(sf, page, labels, title), target)
        except OSError as e:
            print(f"{PROG}: {target}: cannot write ({e.strerror or e})", file=sys.stderr)
            return EXIT_OUTPUT
        print(target)
    return EXIT_OK


if __name__ == "__main__":
    try:
        sys.exit(main())
    except BrokenPipeError:          # stdout closed early (| head): not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(EXIT_OK)
