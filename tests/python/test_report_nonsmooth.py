"""python -m stickslip.report.nonsmooth: the nonsmooth scene from
bench/nonsmooth_table1.py's CSV (data/nonsmooth/table1_vs_eps.csv).

Known answers first: on a hand-made table whose distances are exactly
C eps^p (p = 0.9, C = 40) the scene prints that rate and constant, leaves
out the eps whose class is not the limit's, and states the verdicts the
table implies (a persisting eps = 1e-4 attractor: bistable; a transient
difference).  On the data file, every distance and verdict it prints is
read back from the CSV (nonsmooth_compare.verdicts, the distances to the 3
digits printed), so a scene that printed another file's or a hard-coded
number fails.  Bad input writes nothing; report.md includes nonsmooth.md.
"""

import csv
import json
import math
import sys
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PYDIR = ROOT / "python"
if str(PYDIR) not in sys.path:
    sys.path.insert(0, str(PYDIR))
warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"matplotlib\..*")

from stickslip import nonsmooth_compare as nc  # noqa: E402
from stickslip.report import build as report_cli  # noqa: E402
from stickslip.report import nonsmooth as ns_cli  # noqa: E402

DATA = ROOT / "data/nonsmooth/table1_vs_eps.csv"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _row(v0, model, label, period, dist, start="zero", dist_ref=math.nan, size=0.2):
    return {"v0": f"{v0:g}", "model": model, "start": start, "class": label,
            "period": period or "", "points": period or 150, "size": f"{size:.4g}",
            "dist_limit": f"{dist:.3g}", "dist_eps1e-4": f"{dist_ref:.3g}",
            "status": "complete", "cpu_s": "0.1"}


def _write(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=nc.FIELDS)
        w.writeheader()
        w.writerows(rows)


def test_known_rate_and_verdicts(tmp_path):
    p, c = 0.9, 40.0
    rows = []
    # V0 = 0.1: period 3 at every eps, d = C eps^p exactly (to the 3 digits written)
    for e in (1e-3, 1e-4, 1e-5, 1e-6):
        rows.append(_row(0.1, nc.model_name(e), "period 3", 3, c * e ** p))
    rows.append(_row(0.1, nc.LIMIT, "period 3", 3, 0.0))
    # V0 = 0.2: eps 1e-4 reaches period 4 and persists in the limit; 1e-5, 1e-6 the
    # limit's period 2 (the fit stops at the first eps of another class)
    rows += [_row(0.2, nc.model_name(1e-3), "period 2", 2, 3e-2),
             _row(0.2, nc.model_name(1e-4), "period 4", 4, 0.1),
             _row(0.2, nc.model_name(1e-5), "period 2", 2, 2e-3),
             _row(0.2, nc.model_name(1e-6), "period 2", 2, 2e-4),
             _row(0.2, nc.LIMIT, "period 2", 2, 0.0),
             _row(0.2, f"{nc.LIMIT} from {nc.model_name(1e-4)}", "period 4", 4, 0.1,
                  start="eps=1e-04 section", dist_ref=1e-3),
             _row(0.2, f"{nc.model_name(1e-4)} skip 10000", "period 4", 4, 0.1),
             _row(0.2, f"{nc.LIMIT} skip 10000", "period 2", 2, 0.0)]
    data = tmp_path / "t.csv"
    _write(data, rows)
    out = tmp_path / "rep"
    out.mkdir()
    assert ns_cli.main([str(out), "--data", str(data)]) == 0
    md = (out / "nonsmooth.md").read_text()
    assert (out / "nonsmooth.png").read_bytes()[:8] == PNG_MAGIC
    line = [x for x in md.splitlines() if x.startswith("| 0.1 | 1e-06")]
    assert len(line) == 1, md
    # the rate and the constant from distances rounded to 3 digits: within their rounding
    # (a relative 5e-3 on each distance moves p by <= 1e-2 / ln 10 and C by ~1e-2 x 14 p)
    conv = {v: (pp, cc) for v, _, _, pp, cc, _ in ns_cli.convergence(nc.runs_from_csv(data))}
    assert abs(conv[0.1][0] - p) <= 5e-3 and abs(conv[0.1][1] - c) <= 0.1 * c, conv
    assert f"| {conv[0.1][0]:.2f} | {conv[0.1][1]:.3g} |" in line[0]
    line2 = [x for x in md.splitlines() if x.startswith("| 0.2 | 1e-06, 1e-05 |")]
    assert len(line2) == 1, md           # 1e-4 (period 4) ends the fit
    assert "**V0 = 0.2**" in md and "**bistable**" in md
    assert "still period 4 against period 2" in md
    assert "**V0 = 0.1**" not in md
    assert "eps = 1e-3 differs" not in md


def test_scene_reads_the_data(tmp_path):
    assert ns_cli.main([str(tmp_path)]) == 0
    md = (tmp_path / "nonsmooth.md").read_text()
    runs = nc.runs_from_csv(DATA)
    for v0, differs, long_differs, persists in nc.verdicts(runs):
        assert (f"**V0 = {v0:g}**" in md) == differs, v0
        if differs and persists is not None:
            said = md.split(f"**V0 = {v0:g}**")[1].split("\n")[0]
            assert ("**bistable**" in said) == persists, (v0, said)
    for r in runs:
        if nc.model_name(1e-4) == r.model:
            assert f"{r.dist_limit:.1e}" in md, r
    # the bench's finding: bistable at 0.015 and 0.025 (docs/nonsmooth.md)
    assert md.count("**bistable**") == 2


def test_bad_input_writes_nothing(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    assert ns_cli.main([str(out), "--data", str(tmp_path / "missing.csv")]) == 2
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    assert ns_cli.main([str(out), "--data", str(bad)]) == 2
    nolimit = tmp_path / "nolimit.csv"
    _write(nolimit, [_row(0.1, nc.model_name(1e-4), "period 3", 3, 1e-3)])
    assert ns_cli.main([str(out), "--data", str(nolimit)]) == 2
    assert ns_cli.main([str(tmp_path / "nodir")]) == 2
    assert list(out.iterdir()) == []


def test_report_includes_it(tmp_path):
    (tmp_path / "manifest.json").write_text(json.dumps({"scale": "quick", "scenes": []}))
    assert report_cli.main([str(tmp_path)]) == 0
    assert "### nonsmooth" not in (tmp_path / "report.md").read_text()
    assert ns_cli.main([str(tmp_path)]) == 0
    assert report_cli.main([str(tmp_path)]) == 0
    rep = (tmp_path / "report.md").read_text()
    assert "### nonsmooth: the smoothing eps against its limit" in rep
    assert "#### Convergence to the limit" in rep
