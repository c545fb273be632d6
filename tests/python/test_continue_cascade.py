"""`stickslip continue --cascade N` and stickslip.continuation(cascade=N):
branch switching at every period doubling, recursively (ss_cont_job_run_cascade;
the known answer, a flow whose return map is the Henon map with its first two
doublings explicit, is tests/analyses/test_cont_cascade.c).

On the model: the 8-crossing orbit at V0 = 0.032 continued down loses
stability at its period doubling (0.03198007, test_continue.py); with
--cascade 2 the doubled branch (16 crossings) started there is the one
--switch-pd writes, bitwise (the same ss_continue_orbits_pd from the same
point with the same settings), in the same group /continuation_doubled
(today's readers see it), now with parent 0 and depth 1; the switches
table lists that doubling (branch 1) and nothing skipped; the package's
cascade=2 is the command's file bitwise when saved, and load() gives the
branches back.  The layout of more branches (/continuation_cascade/branch_I)
is checked by a save/load round trip of a cascade with a third branch made
from the second (the writer and the reader only: no third doubling is
computed here).

Defects caught: a cascade that computes another first doubled branch than
--switch-pd, a first doubled branch moved out of /continuation_doubled,
parents or depths lost in the file, switches lost, save() not writing the
cascade, load() not reading it back.
"""
import dataclasses

import h5py
import numpy as np
import pytest

import stickslip
from api_compare import assert_same_file, cli_file, same_bits, saved

ARGS = ("continue", "--branch", "orbit", "--from", "0.032", "--to", "0.025",
        "--stop-at-instability", "--max-points", "6")


@pytest.fixture(scope="module")
def runs(exe, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cascade")
    casc = cli_file(exe, tmp, "cascade", *ARGS, "--cascade", "2")
    spd = cli_file(exe, tmp, "switch_pd", *ARGS, "--switch-pd")
    return casc, spd


def test_first_doubled_branch_is_switch_pds(runs):
    casc, spd = runs
    with h5py.File(casc) as fc, h5py.File(spd) as fs:
        dc, ds = fc["continuation_doubled"], fs["continuation_doubled"]
        assert set(dc) == set(ds)
        for k in ("v0", "x", "period", "multipliers_re", "multipliers_im", "n_unstable"):
            assert same_bits(dc[k][()], ds[k][()]), k
        for k in ds.attrs:
            if k != "end_message":
                assert np.array_equal(dc.attrs[k], ds.attrs[k]), k
        assert dc.attrs["parent"] == 0 and dc.attrs["depth"] == 1
        assert "parent" not in ds.attrs and "continuation_cascade" not in fs
        cg = fc["continuation_cascade"]
        assert cg.attrs["depth"] == 2 and cg.attrs["branches"] == 2
        sw = cg["switches"]
        assert list(sw["parent"][()]) == [0] and list(sw["branch"][()]) == [1]
        assert list(sw["skipped"][()]) == [0] and list(sw["crossings"][()]) == [8]
        ip = int(dc.attrs["from_point"])
        assert sw["point"][0] == ip and sw["v0"][0] == fc["continuation/points/v0"][ip]


def test_api_same_as_cli_and_load(runs, tmp_path):
    casc, _ = runs
    c = stickslip.continuation(branch="orbit", span=(0.032, 0.025), stop_at_instability=True,
                               cascade=2, max_points=6)
    assert [b.crossings for b in c.branches] == [8, 16]
    d = c.branches[1]
    assert d.parent == 0 and d.depth == 1 and c.doubled is d
    assert c.points[d.parent_point].type == "period doubling"
    assert len(c.cascade_switches) == 1 and c.cascade_switches[0]["branch"] == 1
    assert_same_file(casc, saved(c, tmp_path))
    back = stickslip.load(casc)
    assert [b.crossings for b in back.branches] == [8, 16]
    assert back.branches[1].parent == 0 and back.branches[1].depth == 1
    assert same_bits(back.branches[1].eigenvalues, d.eigenvalues)
    assert back.cascade_switches == c.cascade_switches
    assert back.cascade_settings == {"depth": 2, "max_crossings": 1024, "max_branches": 64}
    with pytest.raises(ValueError, match="switch_pd and cascade"):
        stickslip.continuation(branch="orbit", cascade=1, switch_pd=True)
    with pytest.raises(ValueError, match="cascade"):
        stickslip.continuation(cascade=1)   # equilibria
    with pytest.raises(ValueError, match="cascade"):
        stickslip.continuation(branch="orbit", cascade=17)


def test_more_branches_round_trip(runs, tmp_path):
    """A third branch (a copy of the second, as if doubled from the start
    branch's doubling again: parent 0, depth 1) goes to
    /continuation_cascade/branch_2 and comes back with its parent; the
    plot's reader lists the three branches."""
    casc, _ = runs
    c = stickslip.load(casc)
    d = c.branches[1]
    e = dataclasses.replace(d)
    e.parent, e.parent_point, e.depth = 0, d.parent_point, 1
    c.cascade_branches = [d, e]
    c.cascade_switches = c.cascade_switches + [dict(c.cascade_switches[0], branch=2)]
    p = saved(c, tmp_path, "three")
    with h5py.File(p) as f:
        g = f["continuation_cascade/branch_2"]
        assert g.attrs["parent"] == 0 and g.attrs["depth"] == 1
        assert f["continuation_cascade"].attrs["branches"] == 3
        assert same_bits(g["x"][()], f["continuation_doubled/x"][()])
    back = stickslip.load(p)
    assert len(back.branches) == 3 and back.branches[2].parent == 0
    assert same_bits(back.branches[2].values, d.values)
    from stickslip._h5.contio import read_continuation_branches
    bs = read_continuation_branches(p)
    assert [b.crossings for b in bs] == [8, 16, 16]
    assert bs[2].group["parent"] == 0 and bs[2].group["depth"] == 1


@pytest.mark.parametrize("args, words", [
    (["--cascade", "2"], "--branch orbit only"),
    (["--branch", "orbit", "--cascade", "2", "--switch-pd"], "give one"),
    (["--branch", "orbit", "--cascade", "0"], "1..16"),
    (["--branch", "orbit", "--cascade", "17"], "1..16"),
    (["--branch", "orbit", "--cascade-max-branches", "3"], "with --cascade N only"),
    (["--branch", "orbit", "--cascade", "1", "--cascade-max-crossings", "1"], "2..1048576"),
    (["--branch", "orbit", "--cascade", "1", "--cascade-max-branches", "0"], "1..1024"),
    # the cascade switches by the smooth model's maps; the limit has --switch-pd only
    (["--model", "nonsmooth", "--branch", "orbit", "--from", "0.032", "--to", "0.031",
      "--cascade", "2"], "the cascade is the smooth model's"),
])
def test_bad_usage(run, tmp_path, args, words):
    """Bad --cascade usage: exit 2, the option and its range named, no file."""
    out = tmp_path / "bad.h5"
    r = run("continue", *args, "-o", out)
    assert r.returncode == 2 and words in r.stderr, r.stderr
    assert not out.exists()
