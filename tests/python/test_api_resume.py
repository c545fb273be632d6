"""stickslip.bifurcation(..., journal=PATH, resume=True): the sweep journal
of the command (ss_journal.h) from Python, through the library's journal
and its header (ss_sweep_journal_header).

- The command's journal, interrupted after a value, resumed in Python
  (copied first): the values read back are not computed again
  (settings['resumed']), the result's save() is bitwise the file the
  command writes uninterrupted and the file the command writes resuming
  the same journal (api_compare: every dataset and attribute but the run's
  own); the journal is removed when the sweep completes.
- The other way: a Python sweep stopped by its progress callback keeps its
  journal, and `stickslip bifurcation --resume` finishes it into the
  uninterrupted file.
- lyapunov_sweep(..., journal=, resume=) the same both ways (a listed line,
  a ranged 2-D map with rk4 and no attractor shortcut).
- A journal of other settings is refused (ValueError naming the line that
  differs, the journal kept); resume without journal is refused.
Defects caught: a header of the package's own (the command refuses the
package's journal and the other way), loaded values computed again or
stored under another index, a journal left after completion.
"""
import shutil

import numpy as np
import pytest

import stickslip
from api_compare import assert_same_file, cli_file, saved
from test_journal_headers import interrupted

ARGS = ["--n", "6", "--skip", "200", "--keep", "50", "--max-time", "3e4", "--threads", "1"]
KW = dict(n=6, skip=200, keep=50, max_time=3e4, threads=1)


def test_command_journal_resumes_in_python(exe, run, tmp_path):
    out = tmp_path / "int.h5"
    rc, err = interrupted(exe, ["bifurcation", *ARGS], out, records=1)
    assert rc == 130, err
    j = tmp_path / "copy.partial"
    shutil.copy(str(out) + ".partial", j)
    r = stickslip.bifurcation(journal=j, resume=True, **KW)
    assert r.settings["resumed"] >= 1
    assert not j.exists()                                   # completed: removed
    plain = cli_file(exe, tmp_path, "plain", "bifurcation", *ARGS)
    mine = saved(r, tmp_path)
    assert_same_file(plain, mine)
    res = run("bifurcation", *ARGS, "--resume", "-q", "-o", out)
    assert res.returncode == 0, res.stderr
    assert_same_file(out, mine)


def test_python_journal_resumes_in_the_command(exe, run, tmp_path):
    out = tmp_path / "py.h5"
    j = tmp_path / "py.h5.partial"                          # the command's name for it

    def stop_after_two(p):
        if p.done >= 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        stickslip.bifurcation(journal=j, progress=stop_after_two, **KW)
    assert j.exists()
    res = run("bifurcation", *ARGS, "--resume", "-o", out)
    assert res.returncode == 0, res.stderr
    assert "resumed" in res.stderr
    n = int(res.stderr.split("resumed ")[1].split()[0])
    assert 1 <= n < 6, res.stderr
    plain = cli_file(exe, tmp_path, "plain", "bifurcation", *ARGS)
    assert_same_file(plain, out)


def test_other_settings_refused(tmp_path):
    j = tmp_path / "j.partial"

    def stop_at_once(p):
        if p.done >= 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        stickslip.bifurcation(journal=j, progress=stop_at_once, **KW)
    before = j.read_bytes()
    with pytest.raises(ValueError, match="keep = 40"):
        stickslip.bifurcation(journal=j, resume=True, **dict(KW, keep=40))
    assert j.read_bytes() == before
    with pytest.raises(ValueError, match="exists|already"):
        stickslip.bifurcation(journal=j, **KW)             # a new sweep onto a journal
    with pytest.raises(ValueError, match="resume: it needs journal"):
        stickslip.bifurcation(resume=True, **KW)


LSW_ARGS = ["--values", "0.02,0.03,0.04,0.05", "--t-transient", "100", "--t-total", "2000",
            "--threads", "1"]
LSW_KW = dict(values=[0.02, 0.03, 0.04, 0.05], t_transient=100, t_total=2000, threads=1)
LSW2_ARGS = ["--n", "3", "--from", "0.03", "--to", "0.05", "--param2", "mu0", "--from2", "0.7",
             "--to2", "0.8", "--n2", "2", "--t-transient", "100", "--t-total", "500",
             "--attractor", "off", "--method", "rk4", "--threads", "1"]
LSW2_KW = dict(n=3, span=(0.03, 0.05), param2="mu0", span2=(0.7, 0.8), n2=2, t_transient=100,
               t_total=500, attractor="off", method="rk4", threads=1)


@pytest.mark.parametrize("args, kw", [(LSW_ARGS, LSW_KW), (LSW2_ARGS, LSW2_KW)])
def test_lyapunov_sweep_journal_both_ways(exe, run, tmp_path, args, kw):
    """lyapunov_sweep(..., journal=, resume=): the command's journal
    (a listed line; a ranged 2-D map with rk4) resumes in Python into the
    command's file, and a Python journal stopped after two points is
    finished by the command into the same file."""
    out = tmp_path / "int.h5"
    rc, err = interrupted(exe, ["lyapunov-sweep", *args], out, records=1)
    assert rc == 130, err
    j = tmp_path / "copy.partial"
    shutil.copy(str(out) + ".partial", j)
    r = stickslip.lyapunov_sweep(journal=j, resume=True, **kw)
    assert r.settings["resumed"] >= 1 and not j.exists()
    plain = cli_file(exe, tmp_path, "plain", "lyapunov-sweep", *args)
    assert_same_file(plain, saved(r, tmp_path))

    def stop_after_two(p):
        if p.done >= 2:
            raise KeyboardInterrupt

    pj = tmp_path / "py.h5.partial"
    with pytest.raises(KeyboardInterrupt):
        stickslip.lyapunov_sweep(journal=pj, progress=stop_after_two, **kw)
    res = run("lyapunov-sweep", *args, "--resume", "-o", tmp_path / "py.h5")
    assert res.returncode == 0 and "resumed" in res.stderr, res.stderr
    assert_same_file(plain, tmp_path / "py.h5")
