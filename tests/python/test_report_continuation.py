"""python -m stickslip.report.continuation: the continuation scene from the
bench's branches (data/continuation) and the basins' transients at V0 =
0.005 (data/basins), against the numbers in those files, its refusal of
bad input, and its inclusion in report.md.

Every number the scene prints is read back from the files it cites (the
special points' values to the 10 digits printed, the transients' mean
lifetime to the 3 printed), so a scene that cites one file and prints
another's numbers, or a hard-coded value, fails.  Defects caught: a branch
or special point left out of the table, the V0 = 0.02 distance computed
from another point than the Neimark-Sacker one, the V0 = 0.005 verdict
given without the file's settled count, the V0 = 0.01712 fractions not
the file's or an attractor tied to the continued orbit without its file,
an output half-written on bad input, continuation.md not included in
report.md.
"""

import json
import sys
import warnings
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
PYDIR = ROOT / "python"
if str(PYDIR) not in sys.path:
    sys.path.insert(0, str(PYDIR))
warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"matplotlib\..*")

from stickslip.report import build as report_cli  # noqa: E402
from stickslip.report import continuation as cont_cli  # noqa: E402

BRANCHES = ROOT / "data/continuation"
TRANSIENTS = ROOT / "data/basins/transients_v0_0.005.h5"
COEXIST = ROOT / "data/basins/basins_v0_0.01712.h5"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _s(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def test_scene_cites_the_files(tmp_path):
    assert cont_cli.main([str(tmp_path)]) == 0
    md = (tmp_path / "continuation.md").read_text()
    assert (tmp_path / "continuation.png").read_bytes()[:8] == PNG_MAGIC
    assert "![Fig. 5 with the branches](continuation.png)" in md
    files = sorted(BRANCHES.glob("*.h5"))
    assert files
    for p in files:
        with h5py.File(p) as f:
            g = f["continuation"]
            row = [line for line in md.splitlines() if line.startswith(f"| `{p.stem}` |")]
            assert len(row) == 1, p.stem
            assert f"| {_s(g.attrs['end'])} |" in row[0]
            assert f"| {len(g['v0'])} |" in row[0]
            for v in g["points/v0"][()]:
                assert f"{v:.10f}" in row[0], (p.stem, v)
    with h5py.File(BRANCHES / "orbit_0.02_down.h5") as f:
        g = f["continuation"]
        names = [_s(n) for n in np.atleast_1d(g["points/type"].attrs["names"])]
        ns = g["points/v0"][names.index("Neimark-Sacker")]
        mu0 = np.hypot(g["multipliers_re"][0], g["multipliers_im"][0]).max()
    assert f"|mu_1| = {mu0:.4f}" in md and f"V0 = {ns:.10f}, {0.02 - ns:.5f}" in md
    with h5py.File(TRANSIENTS) as f:
        t = f["transients"].attrs
        assert f"mean lifetime {t['mle_mean']:.3g}" in md
        assert f"all {int(t['n_settled'])} of {int(t['n'])}" in md
    assert "V0 = 0.005: a chaotic saddle" in md
    assert "V0 = 0.03: not measured here" in md        # no --v003 given


def test_v003_answer_reads_its_file(tmp_path):
    """With --v003 the answer is the file's: crossings, points, end."""
    v = BRANCHES / "v0_0.03/orbit_0.03_up.h5"
    assert cont_cli.main([str(tmp_path), "--v003", str(v)]) == 0
    md = (tmp_path / "continuation.md").read_text()
    with h5py.File(v) as f:
        g = f["continuation"]
        k, n, end = int(g.attrs["crossings"]), len(g["v0"]), _s(g.attrs["end"])
    assert f"finds the {k}-crossing orbit" in md and f"the branch has {n} points" in md
    assert f"ended: {end}" in md


def test_bad_input_writes_nothing(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cont_cli.main([str(out), "--branches", str(empty)]) == 2
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"not hdf5")
    assert cont_cli.main([str(out), "--transients", str(bad)]) == 2
    assert cont_cli.main([str(tmp_path / "nodir")]) == 2
    assert list(out.iterdir()) == []


def test_report_includes_it(tmp_path):
    (tmp_path / "manifest.json").write_text(json.dumps({"scale": "quick", "scenes": []}))
    assert report_cli.main([str(tmp_path)]) == 0
    assert "### continuation" not in (tmp_path / "report.md").read_text()
    assert cont_cli.main([str(tmp_path)]) == 0
    assert report_cli.main([str(tmp_path)]) == 0
    rep = (tmp_path / "report.md").read_text()
    assert "### continuation: Fig. 5 with the continued branches" in rep
    assert "#### Special points" in rep and "V0 = 0.005: a chaotic saddle" in rep


def test_coexistence_answer_reads_its_files(tmp_path):
    """V0 = 0.01712: the basin fractions are the file's counts; the cycle
    is tied to the continued orbit (its T printed from the orbit file) and
    the unsettled starts to the spectrum from y = 0 only when those files
    lie beside the basins file; a missing --coexist is refused."""
    assert cont_cli.main([str(tmp_path)]) == 0
    md = (tmp_path / "continuation.md").read_text()
    with h5py.File(COEXIST) as f:
        label = f["basins/label"][()]
        counts = f["basins/attractors/count"][()]
        v0 = f.attrs["v0"]
    n, nu = label.size, int((label == -1).sum())
    assert len(counts) >= 1 and nu > 0          # two attractors: a cycle and the rest
    assert f"**V0 = {v0:g}: coexisting attractors, the stable period-1 orbit (" in md
    for c in counts:
        assert f"{c} of {n} starts ({100 * c / n:.1f} %)" in md
    assert f"{nu} starts ({100 * nu / n:.1f} %) are not a cycle" in md
    with h5py.File(COEXIST) as f:
        last = np.nanmax(f["basins/t_settle"][()])
    assert f"every settled start did so by {last:.3g}" in md
    with h5py.File(COEXIST.parent / "orbit_v0_0.02_to_0.01712.h5") as f:
        T = f["continuation/period"][-1]
    assert f"the continued period-1 orbit (`orbit_v0_0.02_to_0.01712.h5`: T = {T:.6f}" in md
    with h5py.File(COEXIST.parent / "lyapunov_v0_0.01712.h5") as f:
        cls = _s(f["lyapunov"].attrs["classification"])
    assert f"classified {cls}" in md
    alone = tmp_path / "alone"
    alone.mkdir()
    (alone / COEXIST.name).write_bytes(COEXIST.read_bytes())
    out = tmp_path / "out"
    out.mkdir()
    assert cont_cli.main([str(out), "--coexist", str(alone / COEXIST.name)]) == 0
    md = (out / "continuation.md").read_text()
    assert f"{nu} starts ({100 * nu / n:.1f} %) are not a cycle" in md
    assert "continued period-1 orbit" not in md and "classified" not in md
    assert "coexisting attractors" not in md    # the unsettled ones may be a transient
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cont_cli.main([str(empty), "--coexist", str(tmp_path / "none.h5")]) == 2
    assert list(empty.iterdir()) == []


def test_doubled_branches_in_the_table(tmp_path):
    """The scene shows every doubled branch of the files (--switch-pd,
    --cascade: data/continuation/orbit_0.032_down_cascade.h5, the
    cascade bench's): a row each after its file's own, labelled with its
    parent, with its crossings, points, end and special points read from
    the file, and a line under "Doubled branches" with the period doubling
    it starts from and whether it leaves stable or unstable.  Defects: the
    doubled branches dropped (the issue's "doubled branch in the report's
    scene"), a doubled branch's special points left out, its start not
    its parent's period doubling."""
    from stickslip._h5.contio import read_continuation_branches
    assert cont_cli.main([str(tmp_path)]) == 0
    md = (tmp_path / "continuation.md").read_text()
    n = 0
    for p in sorted(BRANCHES.glob("*.h5")):
        bs = read_continuation_branches(p)
        for i, b in enumerate(bs[1:], 1):
            head = f"| `{p.stem}` doubled {i} (from branch {int(b.group.get('parent', 0))}) |"
            row = [line for line in md.splitlines() if line.startswith(head)]
            assert len(row) == 1, head
            assert f"| {b.crossings} | {len(b.p)} |" in row[0] and f"| {b.end} |" in row[0]
            for q in b.points:
                assert f"{q.value:.10f}" in row[0], (head, q.value)
            line = [x for x in md.splitlines() if x.startswith(f"- `{p.stem}` doubled {i} ")]
            assert len(line) == 1
            assert f"at V0 = {float(b.group['p0']):.10f}" in line[0]
            assert ("unstable at its first point" in line[0]) == (not b.stable[0])
            n += 1
    assert n >= 1, "no doubled branch among the files"
    assert "#### Doubled branches" in md
