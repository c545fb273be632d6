"""The Table 1 section of the reproduction report: render(scene, dirpath) -> str.

Reads DIR/<scene["file"]> (table1.h5, written by the Table 1 scene of
`stickslip reproduce`, src/cli/table1_scene.c) and returns Markdown: the
published exponents beside ours, in the table's units (log2 per unit of tau:
docs/table1.md), the deviation of each in units of our standard
error, the verdict per value and per row as the scene computed them, and
lambda_8 on its own.  It also writes DIR/table1.png (published against
ours, lambda_1..7), whole or not at all.

The verdict rules are the scene's (see table1_scene.c); the notes below are
the explanations found for the values that do not agree, each with the
evidence in docs/table1.md.  A note is shown only when
its value does not agree, so a note that stops applying disappears.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .h5read import READ_ERRORS, open_file, text
from .plotting import save_png

LN2 = math.log(2)
MARK = {0: "ok", 1: "close", 2: "DIFFERS"}

# (V0 as printed, exponent 1..8) -> why it does not agree (evidence: docs/table1.md).
NOTES = {
    ("0.002", 7): "printed -0.0010 is out of order (lambda_6 = -0.0014 would have to be "
                  ">= lambda_7); ours is -0.0100 with both methods: a misprint of -0.0100, "
                  "by all appearances",
    ("0.032", 4): "printed -0.078 has 3 decimals and is out of order (|lambda_4| > "
                  "|lambda_5| = 0.0250); ours is -0.0078: a misprint of -0.0078",
    ("0.05", 7): "printed -0.899; ours -0.8887, equal to Re(mu)/ln 2 = -0.888703 of the "
                 "fixed point's fast pair, and the same in single precision and without a "
                 "transient: -0.889 with one digit misprinted, as far as we can tell",
    ("0.05", 8): "as lambda_7: printed -0.899 against -0.8887",
}
ROW_NOTES = {
    "0.005": "from zero initial conditions the motion is chaotic for ~1e5 time units (6.5e4 "
             "with RK4, 9.5e4 with CVODE in our runs) before it settles on the periodic "
             "orbit the paper reports; this row uses a transient of 3e5",
}
LAMBDA8_NOTE = (
    "The published lambda_8 is not a contraction rate.  The sum rule fixes the sum of "
    "all 8 exponents to the mean divergence <tr J> (Liouville), and that is -100 to -460 "
    "(log2 units) on the moving rows, against -10 to -45 printed.  With re-orthonormali"
    "sation every 0.5 the 8th vector shrinks by 2^(-50 .. -230) per interval relative to "
    "the others: below the precision of the arithmetic, its R_88 is rounding noise and "
    "lambda_8 sticks at ~log2(eps)/0.5 -- about -46 for single precision (eps = 2^-24, "
    "the 'single-precision floor' column, stored-float emulation) and -94 for double (the "
    "'QR, dt 0.5' column of the paper-scale run).  The printed values follow the single-"
    "precision floor, scaled down on the rows that stick less: Table 1's lambda_8 comes "
    "from a single-precision computation, and the true lambda_8 is the sum-rule column.")


def _cell(x: float, digits: int = 5) -> str:
    return "n/a" if x is None or not math.isfinite(x) else f"{x:+.{digits}f}"


def _plot(v0, pub, ours, sig, path: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 6.5), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    lo = min(np.nanmin(pub[:, :7]), np.nanmin(ours[:, :7]))
    ax.plot([lo, 0.03], [lo, 0.03], lw=0.5, color="0.5")
    for r in range(len(v0)):
        ax.errorbar(pub[r, :7], ours[r, :7], yerr=3 * sig[r, :7], fmt="o", ms=3, lw=0.7,
                    label=f"V0 = {v0[r]:g}")
    ax.set_xscale("symlog", linthresh=1e-3)
    ax.set_yscale("symlog", linthresh=1e-3)
    ax.set_xlabel("Table 1 as printed (log2 / tau)")
    ax.set_ylabel("ours, lambda / ln 2, +- 3 standard errors")
    ax.set_title("Table 1, lambda_1 .. lambda_7", fontsize="medium")
    ax.legend(fontsize="x-small", ncol=2, frameon=False)
    ax.grid(True, lw=0.3, alpha=0.5)
    save_png(fig, path)


def _attractor_section(names, pub, dec, ex, sig, akind, aex, aerr, aper, across, afound,
                       acpu, cpu):
    """The exact exponents of the stable fixed points and periodic orbits
    (`lyapunov --attractor auto`) beside the printed values and our time
    averages."""
    rows = [r for r in range(len(names)) if akind[r] > 0]
    out = ["### The attractors' exact exponents (`stickslip lyapunov --attractor auto`)", "",
           "Where the motion settles on a stable fixed point or periodic orbit, its exponents "
           "need no time average: the real parts of the Jacobian's eigenvalues, or ln|mu| / T "
           "from the Floquet multipliers mu of the orbit (found by Newton on the return map "
           "to V1 = 0; error bars: the change when the maps' tolerance is 100 times looser). "
           "A time average by tangent vectors converges to these; the printed values and ours "
           "above are such averages, with their O(1/T) bias (a complex pair's two exponents, "
           "equal here, come out split). Cells: printed / exact (difference from the printed "
           "value in units of its last digit) / our time average.", ""]
    if not rows:
        return out + ["(no stable fixed point or periodic orbit found on any row)", ""]
    out += ["| V0 | attractor | " + " | ".join(f"lambda_{i + 1}" for i in range(7)) + " | cpu |",
            "| --- | --- |" + " --- |" * 8]
    for r in range(len(names)):
        if akind[r] == 0:
            out.append(f"| {names[r]} | none found (time average only) |" + " |" * 7
                       + f" {acpu[r]:.1f} s |")
            continue
        what = ("fixed point" if akind[r] == 1 else
                f"periodic, T = {aper[r]:.6g} ({across[r]:.0f} crossings), on it by tau = "
                f"{afound[r]:.3g}")
        cells = []
        for i in range(7):
            u = 10.0 ** -dec[r, i]
            p = f"{pub[r, i]:.{dec[r, i]}f}"
            cells.append(f"{p} / {aex[r, i]:+.{max(dec[r, i] + 1, 5)}f} "
                         f"({(aex[r, i] - pub[r, i]) / u:+.1f}) / {ex[r, i]:+.{max(dec[r, i], 4)}f}")
        out.append(f"| {names[r]} | {what} | " + " | ".join(cells)
                   + f" | {acpu[r]:.1f} s (time average: {cpu[r]:.0f} s) |")
    worst = max(float(np.nanmax(aerr[r, :7])) for r in rows)
    out += ["", f"Largest error bar of the exact exponents: {worst:.1e} (log2 units).", ""]
    return out


def render(scene: dict, dirpath) -> str:
    d = Path(dirpath)
    path = d / scene.get("file", "table1.h5")
    out = [f"## {scene.get('figure', 'Table 1')}: Lyapunov spectra", ""]
    try:
        f = open_file(path)
    except OSError as e:
        return "\n".join(out + [f"**{e}; scene not assessed.**", ""])
    try:
        with f:
            g = f["table1"]
            v0 = g["v0"][:]
            rowv = text(g["v0"].attrs["verdict"])
            cls = text(g["v0"].attrs["classification"])
            pub = g["published"][:]
            dec = g["published_decimals"][:].astype(int)
            ex = g["exponents"][:] / LN2
            sig = g["stderr"][:] / LN2
            dev = g["deviation_sigma"][:]
            ver = g["verdict"][:].astype(int)
            div = g["mean_divergence"][:] / LN2
            l8qr = g["lambda8_qr"][:] / LN2
            l8s = g["lambda8_single"][:] / LN2
            l8s_se = g["lambda8_single_stderr"][:] / LN2
            fpre = (g["fixed_point_eig_re"][:] / LN2 if "fixed_point_eig_re" in g
                    else np.full_like(pub, np.nan))
            tt, ttr, cpu = g["t_total"][:], g["t_transient"][:], g["cpu_seconds"][:]
            if "attractor_kind" in g:
                akind = g["attractor_kind"][:].astype(int)
                aex = g["attractor_exponents"][:] / LN2
                aerr = g["attractor_error"][:] / LN2
                aper = g["attractor_period"][:]
                across = g["attractor_crossings"][:]
                afound = g["attractor_t_found"][:]
                acpu = g["attractor_cpu_seconds"][:]
            else:
                akind = None
            settings = text(g.attrs.get("settings", ""))
            scale = text(g.attrs.get("scale", ""))
            s_T, s_tr = g.attrs.get("single_t_total"), g.attrs.get("single_t_transient")
    except READ_ERRORS as e:   # a damaged file or an incomplete one
        return "\n".join(out + [f"**{path}: cannot read ({e}); scene not assessed.**", ""])
    names = [f"{x:g}" for x in v0]
    out += [f"Scale {scale}: {settings}; zero initial conditions, transient "
            f"{ttr.min():g} ({', '.join(f'{ttr[r]:g} at V0 = {names[r]}' for r in range(len(v0)) if ttr[r] != ttr.min())}); "
            f"{cpu.sum():.0f} s CPU in all.  Units: log2 per unit of tau, Table 1's (see "
            "below); ours are lambda / ln 2.  Verdict per value: **ok** within the error bars "
            "of two estimates at the same T plus the printed rounding, **close** within 5 "
            "more units of the last printed digit, **DIFFERS** beyond.", ""]
    if scale == "quick":
        out += ["At the quick scale T is a tenth of the paper's: the zero bands are ~3 times "
                "wider, so fewer exponents can be told from zero (the classification) or from "
                "the printed values; `--scale paper` runs the paper's T.", ""]
    if scene.get("paper_text"):
        out += [f"> {scene['paper_text']}", ""]

    # the log base, from the stable fixed points
    fp = [r for r in range(len(v0)) if np.all(np.isfinite(fpre[r])) and fpre[r, 0] < 0]
    if fp:
        out += ["**The table's logarithm is base 2.**  At a stable fixed point the exponents "
                "are the real parts of the Jacobian's eigenvalues (`stickslip fixed-point`):", ""]
        out += ["| V0 | printed | Re(mu)/ln 2 | Re(mu) (natural) | Re(mu)/ln 10 |",
                "| --- | --- | --- | --- | --- |"]
        for r in fp:
            out.append(f"| {names[r]} | {', '.join(f'{p:g}' for p in pub[r])} | "
                       f"{', '.join(f'{x:.4f}' for x in fpre[r])} | "
                       f"{', '.join(f'{x * LN2:.4f}' for x in fpre[r])} | "
                       f"{', '.join(f'{x * LN2 / math.log(10):.4f}' for x in fpre[r])} |")
        out.append("")

    out += ["| V0 | paper | ours | row verdict | T |", "| --- | --- | --- | --- | --- |"]
    for r in range(len(v0)):
        out.append(f"| {names[r]} | {cls[r].split('paper: ')[-1].split(' --')[0]} | "
                   f"{cls[r].split('; paper')[0]} | {rowv[r]} | {tt[r]:g} |")
    out.append("")

    out += ["### lambda_1 .. lambda_7: printed / ours +- standard error (deviation in "
            "standard errors) verdict", ""]
    out += ["| V0 | " + " | ".join(f"lambda_{i + 1}" for i in range(7)) + " |",
            "| --- |" + " --- |" * 7]
    for r in range(len(v0)):
        cells = []
        for i in range(7):
            p = f"{pub[r, i]:.{dec[r, i]}f}"
            cells.append(f"{p} / {ex[r, i]:+.{max(dec[r, i], 4)}f} +- {sig[r, i]:.1e} "
                         f"({dev[r, i]:+.1f}) {MARK[ver[r, i]]}")
        out.append(f"| {names[r]} | " + " | ".join(cells) + " |")
    out.append("")
    notes = [(names[r], i + 1, NOTES[(names[r], i + 1)]) for r in range(len(v0))
             for i in range(8) if (names[r], i + 1) in NOTES and ver[r, i] != 0]
    rnotes = [(n, t) for n, t in ROW_NOTES.items() if n in names]
    if notes or rnotes:
        out += ["Where they differ:", ""]
        out += [f"- V0 = {n}, lambda_{i}: {t}." for n, i, t in notes if i < 8]
        out += [f"- V0 = {n}: {t}." for n, t in rnotes]
        out.append("")

    if akind is not None:
        out += _attractor_section(names, pub, dec, ex, sig, akind, aex, aerr, aper, across,
                                  afound, acpu, cpu)

    out += ["### lambda_8", "", LAMBDA8_NOTE, ""]
    out += ["| V0 | printed | <tr J> | ours: sum rule | QR, dt 0.5, double | "
            f"single-precision floor (T = {s_T:g} after {s_tr:g}) |",
            "| --- | --- | --- | --- | --- | --- |"]
    for r in range(len(v0)):
        out.append(f"| {names[r]} | {pub[r, 7]:.{dec[r, 7]}f} | {div[r]:.2f} | "
                   f"{ex[r, 7]:.2f} +- {sig[r, 7]:.2f} | {_cell(l8qr[r], 2)} | "
                   f"{l8s[r]:.2f} +- {l8s_se[r]:.2f} |")
    out.append("")
    try:
        _plot(v0, pub, ex, sig, d / "table1.png")
        out += ["![Table 1: published against ours](table1.png)", ""]
    except (OSError, ValueError) as e:
        out += [f"(table1.png not written: {e})", ""]
    return "\n".join(out)
