"""python -m stickslip.plot.continuation: branches of `stickslip continue`
over a Fig. 5 diagram.

Inputs: a real equilibrium branch from the program (V0 0.05 -> 0.02, with
its Hopf point; milliseconds), a periodic branch made here with a known
stability change and a Neimark-Sacker point, written through the library's
own writer (Continuation.save: the program's layout without the seconds of
an orbit continuation), and a small bifurcation file (test_bifurcation_
report.write_bif's layout).  The figure is checked by its artists (the
data of each line, its style, the markers and labels) and the command by
its files and exit statuses.  Each test names the defect it catches.
"""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

PYDIR = Path(__file__).resolve().parents[2] / "python"
if str(PYDIR) not in sys.path:
    sys.path.insert(0, str(PYDIR))

from stickslip._h5.contio import read_continuation_file  # noqa: E402
from stickslip._h5.sectionio import read_section_file  # noqa: E402
from stickslip.plot import continuation as cont_cli  # noqa: E402
from stickslip.plot.contplot import continuation_figure, runs  # noqa: E402
from test_bifurcation_report import write_bif  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
NS_V0 = 0.0157


@pytest.fixture(scope="module")
def files(exe, tmp_path_factory):
    import stickslip
    d = tmp_path_factory.mktemp("cont")
    eq = d / "eq.h5"
    r = subprocess.run([exe, "continue", "--from", "0.05", "--to", "0.02", "-q", "-o", str(eq)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    # a periodic branch: stable from 0.02 down to NS_V0, unstable below
    p = np.linspace(0.02, 0.0155, 10)
    x = np.zeros((10, 8))
    x[:, 0] = 0.04 + 0.5 * (p - 0.0155)
    mu = np.full((10, 7), 0.5 + 0j)
    mu[:, 0] = mu[:, 1] = 0.0
    mu[:, 0] = (1 + 40 * (NS_V0 - p)) * np.exp(0.3j)
    mu[:, 1] = np.conj(mu[:, 0])
    nu = (np.abs(mu) > 1).sum(axis=1)
    after = int(np.flatnonzero(nu)[0]) - 1
    ns = stickslip.SpecialPoint(type="Neimark-Sacker", value=NS_V0,
                                x=np.r_[0.04 + 0.5 * (NS_V0 - 0.0155), np.zeros(7)],
                                period=7.0, eigenvalue=complex(np.exp(0.3j)), after=after,
                                bracket=1e-8, changes=2)
    job = stickslip._core.cont_job_default("periodic")
    job.update(start="y0", to=0.0155)
    c = stickslip.Continuation(branch="periodic", param="v0", values=p, x=x,
                               period=np.full(10, 7.0), eigenvalues=mu, n_unstable=nu,
                               iterations=np.full(10, 2), ds=np.r_[0, np.full(9, 5e-4)],
                               points=[ns], end="parameter bound", model=stickslip.Model(),
                               settings=dict(job, y0=np.zeros(8)), crossings=1)
    orb = d / "orb.h5"
    c.save(orb)
    rng = np.random.default_rng(17)
    sets = [{"v0": v, "y": np.column_stack([rng.normal(0.04, 0.01, 5), np.zeros((5, 7))])}
            for v in np.linspace(0.012, 0.05, 8)]
    bif = d / "fig5.h5"
    write_bif(bif, sets, keep=5)
    return {"eq": eq, "orb": orb, "bif": bif, "ns_after": after}


def test_runs_join_the_pieces():
    """Defect: a gap (or an overlap that hides it) between the stable and
    the unstable piece: each run reaches the next run's first point."""
    st = np.array([1, 1, 1, 0, 0, 1], dtype=bool)
    assert runs(st) == [(0, 4, True), (3, 6, False), (5, 6, True)]
    assert runs(np.array([True])) == [(0, 1, True)]


def test_figure_styles_and_points(files):
    """Defects: unstable points drawn solid (or stable dashed), a branch
    drawn against the wrong column or parameter, a special point without
    its marker or label, the sweep's dots missing."""
    eq, orb = read_continuation_file(files["eq"]), read_continuation_file(files["orb"])
    sf = read_section_file(files["bif"], want="bifurcation")
    fig = continuation_figure([eq, orb], sf, "X1")
    ax = fig.axes[0]
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata())]
    dots = [ln for ln in lines if ln.get_marker() == "." and ln.get_linestyle() == "None"]
    assert len(dots) == 1 and len(dots[0].get_xdata()) == sum(s.kept for s in sf.sets)
    for cf in (eq, orb):
        mine = [ln for ln in lines if ln.get_linestyle() in ("-", "--")
                and set(np.asarray(ln.get_xdata())) <= set(cf.p)]
        assert mine, cf.path
        for ln in mine:
            xs = np.asarray(ln.get_xdata())
            idx = [int(np.flatnonzero(cf.p == v)[0]) for v in xs]
            np.testing.assert_array_equal(ln.get_ydata(), cf.x[idx, cf.col("X1")])
            # every point of a piece but its joining last one has the piece's stability
            want = ln.get_linestyle() == "-"
            assert all(cf.stable[i] == want for i in idx[:-1]), (ln.get_linestyle(), idx)
        assert {ln.get_linestyle() for ln in mine} == {"-", "--"}
    texts = [t.get_text() for t in ax.texts]
    assert any(t.startswith("H 0.03495") for t in texts), texts
    assert f"NS {NS_V0:.6g}" in texts, texts
    marks = [ln for ln in lines if ln.get_marker() in ("D", "o")]
    assert {(float(ln.get_xdata()[0]), ln.get_marker()) for ln in marks} >= \
        {(NS_V0, "o"), (eq.points[0].value, "D")}
    labels = ax.get_legend_handles_labels()[1]
    for w in ("stable", "unstable", "H: Hopf", "NS: Neimark-Sacker", "period-1 orbits from"):
        assert any(w in lab for lab in labels), (w, labels)


def test_command_writes_the_figure(files, tmp_path):
    out = tmp_path / "ov.png"
    rc = cont_cli.main([str(files["eq"]), str(files["orb"]), "--bifurcation",
                        str(files["bif"]), "-o", str(out), "--var", "X1"])
    assert rc == 0 and out.read_bytes()[:8] == PNG_MAGIC
    assert [p.name for p in tmp_path.iterdir()] == ["ov.png"]   # no temporary left


def test_default_output_next_to_the_first_file(files, tmp_path):
    src = tmp_path / "b.h5"
    src.write_bytes(files["eq"].read_bytes())
    assert cont_cli.main([str(src)]) == 0
    assert (tmp_path / "b.png").read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize("case", ["missing", "not_continuation", "bif_as_branch",
                                  "overwrite", "extension", "bad_bifurcation"])
def test_refusals(files, tmp_path, capsys, case):
    """Defects: a traceback instead of a message naming the input, exit 0 on
    bad input, a figure over the input, a figure in an unknown format."""
    eq = str(files["eq"])
    out = str(tmp_path / "x.png")
    args, name = {
        "missing": ([str(tmp_path / "none.h5"), "-o", out], "none.h5"),
        "not_continuation": ([str(files["bif"]), "-o", out], "fig5.h5"),
        "bif_as_branch": ([eq, str(files["bif"]), "-o", out], "fig5.h5"),
        "overwrite": ([eq, "-o", eq], "eq.h5"),
        "extension": ([eq, "-o", str(tmp_path / "x.jpg")], "x.jpg"),
        "bad_bifurcation": ([eq, "--bifurcation", eq, "-o", out], "eq.h5"),
    }[case]
    assert cont_cli.main(args) == 2
    err = capsys.readouterr().err
    assert name in err and "Traceback" not in err, err
    assert list(tmp_path.iterdir()) == []


def test_help_is_quick_and_imports_no_matplotlib():
    """Defect: --help paying for matplotlib (the other tools' rule)."""
    code = ("import sys; from stickslip.plot import continuation as c\n"
            "try:\n    c.main(['--help'])\nexcept SystemExit:\n    pass\n"
            "assert 'matplotlib' not in sys.modules and 'h5py' not in sys.modules")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env={"PYTHONPATH": str(PYDIR), "PATH": "/usr/bin:/bin"}, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "--bifurcation" in r.stdout and "BRANCH.h5" in r.stdout


def test_doubled_branch_is_drawn(files, tmp_path):
    """A `continue --switch-pd` file holds the doubled branch in
    /continuation_doubled (docs/hdf5-layout.md): the reader returns it after
    the base branch and the figure draws it as a branch of its own, labelled
    as the doubled one.  The file here is the fixture's orbit file with a copy
    of its branch as the doubled one (crossings 2, from 1).  Defects: the
    doubled branch dropped (the figure of a --switch-pd file without it), or
    drawn under the base branch's label."""
    import shutil

    import h5py
    from stickslip._h5.contio import read_continuation_branches

    src = tmp_path / "pd.h5"
    shutil.copy(files["orb"], src)
    with h5py.File(src, "r+") as f:
        f.copy("continuation", "continuation_doubled")
        d = f["continuation_doubled"]
        d.attrs["crossings"] = 2
        d.attrs["from_crossings"] = 1
        d.attrs["from_point"] = 0
    assert len(read_continuation_branches(files["orb"])) == 1
    base, dbl = read_continuation_branches(src)
    assert base.crossings == 1 and dbl.crossings == 2
    fig = continuation_figure([base, dbl], None, "X1")
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert any(lab.startswith("period-1 orbits from") for lab in labels), labels
    assert any(lab.startswith("period-2 orbits, doubled at PD") for lab in labels), labels
    out = tmp_path / "pd.png"
    assert cont_cli.main([str(src), "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == PNG_MAGIC
