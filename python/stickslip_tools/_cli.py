"""What the `python -m stickslip_tools.<module>` entry points share: the
argument parser of the plot modules (FILE.h5, -o, --title, --classify,
--version), reading a section or bifurcation file with the message on
failure, the refusal to overwrite the input, writing a figure with the
message and exit status on failure, and the `__main__` wrapper.

Imports neither matplotlib nor h5py: plotting.save_png and sectionio are
imported when used, so --help and usage errors stay quick.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from . import EXIT_OK, EXIT_OUTPUT, EXIT_USAGE, __version__

EPILOG = "Exit status: 0 success, 2 bad usage or input, 4 output error."


def h5_parser(prog: str, description: str, file_help: str,
              output_help: str) -> argparse.ArgumentParser:
    """The parser of a plot module: FILE.h5 and -o; the caller adds its own
    options and ends with add_common()."""
    ap = argparse.ArgumentParser(prog=prog, description=description, epilog=EPILOG)
    ap.add_argument("file", metavar="FILE.h5", help=file_help)
    ap.add_argument("-o", "--output", metavar="OUT.png", help=output_help)
    return ap


def add_common(ap: argparse.ArgumentParser, title_help: str,
               classify_help: str | None = None) -> argparse.ArgumentParser:
    """--title, --classify (when classify_help is given) and --version, in that order."""
    ap.add_argument("--title", help=title_help)
    if classify_help is not None:
        ap.add_argument("--classify", action="store_true", help=classify_help)
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    return ap


def read_sections(prog: str, src: Path, want: str | None = None):
    """The section or bifurcation file src (sectionio.read_section_file), or
    None, with the message on stderr, when it is unusable or holds no V0."""
    from .sectionio import SectionFileError, read_section_file

    try:
        sf = read_section_file(src, want=want)
    except SectionFileError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return None
    if not sf.sets:
        print(f"{prog}: {src}: the file holds no value of V0", file=sys.stderr)
        return None
    return sf


def overwrites_input(prog: str, src: Path, out: Path, targets=None) -> bool:
    """True, with the message on stderr, when out (or any of targets, the
    files out stands for) is the input file src."""
    if any(Path(t).resolve() == src.resolve() for t in (targets or [out])):
        print(f"{prog}: {out}: the output would overwrite the input", file=sys.stderr)
        return True
    return False


def write_figure(prog: str, fig, target) -> int:
    """Write fig as PNG to target (whole or not at all) and print target:
    EXIT_OK; on an OSError the message on stderr and EXIT_OUTPUT."""
    from .plotting import save_png

    try:
        save_png(fig, target)
    except OSError as e:
        print(f"{prog}: {target}: cannot write ({e.strerror or e})", file=sys.stderr)
        return EXIT_OUTPUT
    print(target)
    return EXIT_OK


def run_main(main) -> None:
    """sys.exit(main()), a closed stdout (| head) not being an error of ours,
    an unreadable input a message and EXIT_USAGE."""
    try:
        sys.exit(main())
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(EXIT_OK)
    except (OSError, RuntimeError) as e:
        # the last resort for a read of a damaged input that no reader
        # turned into its own message: a message and status 2, no traceback
        print(f"python -m {main.__module__}: {e}", file=sys.stderr)
        sys.exit(EXIT_USAGE)
