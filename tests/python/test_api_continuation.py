"""stickslip.continuation: the branches of the sliding model in-process,
against their known special point and against `stickslip continue`.

Known answer: the equilibrium branch from V0 = 0.05 down loses stability
at the Hopf point V0* = sqrt(alpha / (3 beta)) (fk'(V0) = 0 removes the
only damping; all four pairs cross at once), located within the bound of
ss_continue.h, |p - p*| <= locate_tol |t_p| + newton_tol with |t_p| <= 1
(a unit tangent); the eigenvalues carry no integration error (the analytic
Jacobian).

The same numbers as the program: the package calls the library's job
(ss_cont_job_run) that `stickslip continue` calls, on the same input, so
every array is compared by its bytes (tolerance 0: the same object code on
the same input), and save() must write the program's file (the same
writer, ss_file_continuation_write), load() read it back.

Defects caught: a default of the package that differs from the command's
(a step, a tolerance, the orbits' newton_tol 1e3 orbit_rtol), a setting
passed to the wrong field, a branch dict decoded with a point or a column
shifted, special points lost or retyped, save() of its own layout, a
start result whose point is not used, a failure that passes silently.
"""
import math
import warnings

import h5py
import numpy as np
import pytest

import stickslip
from api_compare import assert_same, assert_same_file, cli_file, same_bits, saved


def test_equilibria_hopf_known_answer():
    c = stickslip.continuation(span=(0.05, 0.02))
    assert c.branch == "equilibria" and c.param == "v0" and c.end == "parameter bound"
    m = c.model
    vstar = math.sqrt(m.alpha / (3 * m.beta))
    assert abs(vstar - 0.0349590541650) < 1e-12        # the value the issue quotes
    s = c.settings
    tol = s["locate_tol"] + s["newton_tol"]             # ss_continue.h's bound
    assert [p.type for p in c.points] == ["Hopf"]
    h = c.points[0]
    assert abs(h.value - vstar) <= tol, (h.value, vstar, tol)
    assert h.changes == 8                                # all four pairs at once
    assert abs(h.eigenvalue.real) < 1e-6 and h.eigenvalue.imag != 0
    assert c.values[h.after] >= h.value >= c.values[h.after + 1]
    # stability on either side, from the eigenvalues themselves
    np.testing.assert_array_equal(c.n_unstable, (c.eigenvalues.real > 0).sum(axis=1))
    assert c.stable[c.values > vstar].all() and not c.stable[c.values < vstar].any()
    assert c.x.shape == (len(c.values), 8) and same_bits(c["X1"], c.x[:, 0])
    assert (c.period == 0).all() and c.multipliers is None and c.crossings == 0
    assert c.values[0] == 0.05 and c.values[-1] == 0.02
    assert c.special("Hopf") == c.points and c.special("fold") == []


def test_equilibria_same_as_cli(exe, tmp_path):
    c = stickslip.continuation(span=(0.05, 0.02))
    f = cli_file(exe, tmp_path, "cli", "continue", "--from", "0.05", "--to", "0.02")
    for name, arr in (("v0", c.values), ("x", c.x), ("period", c.period),
                      ("eigenvalues_re", c.eigenvalues.real),
                      ("eigenvalues_im", c.eigenvalues.imag), ("ds", c.ds),
                      ("points/v0", [p.value for p in c.points]),
                      ("points/ev_re", [p.eigenvalue.real for p in c.points]),
                      ("points/bracket", [p.bracket for p in c.points])):
        assert_same(np.asarray(arr, dtype=float), f, f"continuation/{name}")
    assert_same_file(f, saved(c, tmp_path))
    back = stickslip.load(f)
    assert isinstance(back, stickslip.Continuation)
    assert same_bits(back.eigenvalues, c.eigenvalues) and same_bits(back.x, c.x)
    assert [(p.type, p.value, p.after) for p in back.points] == \
        [(p.type, p.value, p.after) for p in c.points]
    assert_same_file(f, saved(back, tmp_path, "again"))   # load -> save: the same file


@pytest.fixture(scope="module")
def orbit_branch():
    """A short periodic branch: the attractor search at V0 = 0.02 finds the
    period-1 orbit (~3 s)."""
    return stickslip.continuation(branch="orbit", span=(0.02, 0.0199))


def test_orbit_same_as_cli(exe, tmp_path, orbit_branch):
    """The integrations are deterministic, so the multipliers, periods and
    counters are bitwise the command's too."""
    c = orbit_branch
    f = cli_file(exe, tmp_path, "cli", "continue", "--branch", "orbit", "--from", "0.02",
                 "--to", "0.0199")
    assert c.branch == "periodic" and c.crossings == 1 and c.end == "parameter bound"
    assert c.found is not None and c.found.kind == "periodic" and c.found.crossings == 1
    assert c.eigenvalues.shape == (len(c.values), 7)    # n - 1: no trivial multiplier
    assert same_bits(c.multipliers, c.eigenvalues)
    assert (c.x[:, 4] == 0).all() and (c.period > 0).all()
    np.testing.assert_array_equal(c.n_unstable, (np.abs(c.eigenvalues) > 1).sum(axis=1))
    assert c.settings["newton_tol"] == 1e3 * c.settings["orbit_rtol"]
    for name, arr in (("v0", c.values), ("x", c.x), ("period", c.period),
                      ("multipliers_re", c.eigenvalues.real),
                      ("multipliers_im", c.eigenvalues.imag)):
        assert_same(arr, f, f"continuation/{name}")
    assert_same_file(f, saved(c, tmp_path))


def test_start_from_results():
    """A fixed_point() result starts the equilibrium branch at its model's
    V0 from its point (the root finder converges at once: 0 or 1
    iterations); the branch is the same as from the default guess."""
    fp = stickslip.fixed_point(stickslip.Model(v0=0.05))
    c = stickslip.continuation(start=fp, span=(0.05, 0.04))
    ref = stickslip.continuation(span=(0.05, 0.04))
    assert c.values[0] == 0.05 and c.settings["y0"].tolist() == fp.y.tolist()
    # the first points agree within the root finders' tolerance (1e-14 residual)
    np.testing.assert_allclose(c.x[0], ref.x[0], rtol=0, atol=1e-13)
    assert len(c.values) == len(ref.values) and c.end == "parameter bound"
    with pytest.raises(ValueError, match="span\\[0\\] must be"):
        stickslip.continuation(start=fp, span=(0.04, 0.03))
    with pytest.raises(ValueError, match="FixedPoint starts an equilibrium"):
        stickslip.continuation(start=fp, branch="orbit")


@pytest.mark.parametrize("kw, words", [
    ({"branch": "foo"}, ["branch", "'equilibrium' or 'orbit'"]),
    ({"param": "zz"}, ["param", "unknown parameter 'zz'"]),
    ({"param": "eps"}, ["span", "(from, to)"]),
    ({"span": (0.02, 0.02)}, ["from", "must differ"]),
    ({"param": "eps", "span": (1e-4, -1.0)}, ["to = -1", "> 0", "eps"]),
    ({"crossings": 2}, ["crossings", "start='y0'"]),
    ({"max_period_time": 10.0}, ["max_period", "periodic orbits only"]),
    ({"ds": 0.5}, ["ds = 0.5", "(ds_min, ds_max]"]),
    ({"newton_tol": 2.0}, ["newton_tol = 2", "(0, 1)"]),
    ({"max_points": 1}, ["max_points", ">= 2"]),
    ({"orbit_rtol": 1e-3}, ["orbit_rtol", "[1e-14, 1e-6]"]),
    ({"start": "x"}, ["start", "'search', 'y0'"]),
])
def test_bad_input(kw, words):
    with pytest.raises(ValueError) as e:
        stickslip.continuation(**kw)
    for w in words:
        assert w in str(e.value), (w, str(e.value))


def test_wrong_kind_says_which_branch():
    """At V0 = 0.05 the attractor is the stable equilibrium: no orbit branch
    starts there, and the error names the branch to ask for."""
    with pytest.raises(stickslip.SolverError, match="fixed point.*branch='equilibrium'"):
        stickslip.continuation(branch="orbit", span=(0.05, 0.04))


def test_failure_warns_and_keeps_the_branch(tmp_path):
    """Steps >= 6e-3 cannot cross the Hopf point (four pairs at once): the
    corrector fails above ds_min; the branch so far comes back with a
    warning, end 'failure' and the message (the command exits 3 there)."""
    with pytest.warns(RuntimeWarning, match="ended in a failure"):
        c = stickslip.continuation(span=(0.05, 0.02), ds=1e-2, ds_min=6e-3)
    assert c.end == "failure" and "fell below ds_min" in c.end_message
    assert c.end_status != 0 and len(c.values) >= 2
    back = stickslip.load(saved(c, tmp_path))
    assert back.end == "failure" and back.end_message == c.end_message


def test_switch_pd_same_as_cli(exe, tmp_path):
    """switch_pd=True is the command's --switch-pd: the doubled branch from
    the 8-crossing orbit's period doubling near V0 = 0.03198 (16 crossings;
    its numbers checked in test_continue.py), bitwise the command's file
    when saved (both groups), and back from load."""
    args = ("continue", "--branch", "orbit", "--from", "0.032", "--to", "0.025",
            "--stop-at-instability", "--switch-pd", "--max-points", "6")
    f = cli_file(exe, tmp_path, "cli", *args)
    c = stickslip.continuation(branch="orbit", span=(0.032, 0.025), stop_at_instability=True,
                               switch_pd=True, max_points=6)
    assert c.crossings == 8 and c.points[c.doubled_from].type == "period doubling"
    d = c.doubled
    assert d is not None and d.crossings == 16 and d.branch == "periodic"
    assert_same(d.values, f, "continuation_doubled/v0")
    assert_same(d.x, f, "continuation_doubled/x")
    assert_same_file(f, saved(c, tmp_path))
    back = stickslip.load(f)
    assert back.doubled is not None and back.doubled_from == c.doubled_from
    assert same_bits(back.doubled.eigenvalues, d.eigenvalues)
    with pytest.raises(ValueError, match="switch_pd"):
        stickslip.continuation(span=(0.05, 0.04), switch_pd=True)


def test_max_halvings_ends_the_branch(tmp_path):
    """With max_newton=1 no step of the equilibrium branch from V0 = 0.05
    converges at its first length (the predictor's error ~ ds^2 is above
    newton_tol after one iteration until ds ~ 1e-4): each step creeps on
    after halvings.  max_halvings=2 ends the branch at the third halving
    since the last step that converged at its first length, here before
    the second point (ds 1e-3 / 2^3); 0 (no cap) runs on to max_points."""
    with pytest.warns(RuntimeWarning, match="ended in a failure"):
        c = stickslip.continuation(span=(0.05, 0.04), max_newton=1, max_halvings=2)
    assert c.end == "failure" and len(c.values) == 1
    assert "halved 3 times (max_halvings = 2)" in c.end_message and "1.25e-04" not in \
        c.end_message and "down to 0.000125" in c.end_message, c.end_message
    assert c.settings["max_halvings"] == 2
    back = stickslip.load(saved(c, tmp_path))
    assert back.settings["max_halvings"] == 2 and back.end_message == c.end_message
    with warnings.catch_warnings():
        warnings.simplefilter("error")   # no failure: no warning
        c0 = stickslip.continuation(span=(0.05, 0.04), max_newton=1, max_halvings=0,
                                    max_points=40)
    assert c0.end == "max points" and len(c0.values) == 40
    with pytest.raises(ValueError, match="max_halvings"):
        stickslip.continuation(span=(0.05, 0.04), max_halvings=1001)


def test_stop_at_instability_same_as_cli(exe, tmp_path):
    """stop_at_instability=True is the command's --stop-at-instability: the
    branch ends at the Hopf point V0* ('lost stability', its last point the
    first unstable one), bitwise the command's arrays and file, and the
    setting survives save -> load.  Catches the keyword passed to no field
    or the wrong one, and a loaded file that forgets it."""
    c = stickslip.continuation(span=(0.05, 0.02), stop_at_instability=True)
    assert c.end == "lost stability" and c.settings["stop_at_instability"] is True
    assert [p.type for p in c.points] == ["Hopf"] and c.points[0].after == len(c.values) - 2
    assert c.n_unstable[-1] == 8 and (c.n_unstable[:-1] == 0).all()
    f = cli_file(exe, tmp_path, "cli", "continue", "--from", "0.05", "--to", "0.02",
                 "--stop-at-instability")
    for name, arr in (("v0", c.values), ("x", c.x), ("eigenvalues_re", c.eigenvalues.real)):
        assert_same(np.asarray(arr, dtype=float), f, f"continuation/{name}")
    assert_same_file(f, saved(c, tmp_path))
    back = stickslip.load(f)
    assert back.end == "lost stability" and back.settings["stop_at_instability"] is True
    assert stickslip.continuation(span=(0.05, 0.02)).settings["stop_at_instability"] is False
    with pytest.raises(ValueError, match="stop_at_instability"):
        stickslip.continuation(span=(0.05, 0.02), stop_at_instability="yes")


def test_progress_reports_points():
    seen = []
    c = stickslip.continuation(span=(0.05, 0.04), progress=seen.append)
    assert seen and seen[-1].phase == "done" and seen[-1].done == len(c.values)
    assert all(p.analysis == "continuation" for p in seen)


def test_max_period_time_ends_an_orbit_branch(orbit_branch):
    """From the search's orbit (an Attractor as the start: Newton from its
    point, no search) towards smaller V0, where the period grows (7.0473 at
    0.02, 7.0503 at 0.01997): a bound just above the first point's period
    ends the branch at the second point as 'max period', a success (no
    failure warning)."""
    a = orbit_branch.found
    assert a.model.v0 == 0.02 and a.kind == "periodic"
    bound = float(orbit_branch.period[0]) * (1 + 1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = stickslip.continuation(start=a, branch="orbit", span=(0.02, 0.0195),
                                   max_period_time=bound)
    assert c.settings["start"] == "y0" and c.crossings == a.crossings
    assert c.end == "max period" and len(c.values) == 2, (c.end, c.period)
    assert c.period[1] > bound >= c.period[0]
    # the first point: the same orbit the search's Newton found
    np.testing.assert_allclose(c.x[0], orbit_branch.x[0], rtol=0,
                               atol=10 * c.settings["newton_tol"])


def test_segments_same_as_cli_and_single_shooting(exe, tmp_path):
    """Multiple shooting (segments=4 of the 8 crossings at V0 = 0.032): the
    package's branch is bitwise the command's (`--segments 4`), the file
    records it (attribute `segments`, read back by load), and its first
    point is single shooting's orbit: the state within 1e-6 and every
    multiplier within 1e-6 (both Newtons stop at newton_tol = 1e-8 in the
    relative max-norm, the maps and monodromies carry ~1e3 orbit_rtol =
    1e-8 of integration error, and the multipliers move with the point by
    ||dM/dx|| times that error, <= ~100 on this stiff model: 1e-6).
    A single-shooting file has no `segments` attribute (files as before)."""
    kw = dict(branch="orbit", span=(0.032, 0.0321), max_points=3)
    c = stickslip.continuation(segments=4, **kw)
    f = cli_file(exe, tmp_path, "cli", "continue", "--branch", "orbit", "--from", "0.032",
                 "--to", "0.0321", "--max-points", "3", "--segments", "4")
    assert c.crossings == 8 and c.segments == 4 and c.settings["segments"] == 4
    with h5py.File(f) as h:
        assert h["continuation"].attrs["segments"] == 4
    for name, arr in (("v0", c.values), ("x", c.x), ("period", c.period),
                      ("multipliers_re", c.eigenvalues.real),
                      ("multipliers_im", c.eigenvalues.imag)):
        assert_same(arr, f, f"continuation/{name}")
    p4 = saved(c, tmp_path, "s4")
    back = stickslip.load(p4)
    assert back.segments == 4 and back.settings["segments"] == 4
    assert_same_file(f, p4)
    assert_same_file(f, saved(back, tmp_path, "s4back"))
    c1 = stickslip.continuation(**kw)
    assert c1.segments == 1 and c1.crossings == 8
    with h5py.File(saved(c1, tmp_path, "s1")) as h:
        assert "segments" not in h["continuation"].attrs
    np.testing.assert_allclose(c.x[0], c1.x[0], rtol=0, atol=1e-6)
    np.testing.assert_allclose(c.eigenvalues[0], c1.eigenvalues[0], rtol=0, atol=1e-6)
    with pytest.raises(ValueError, match="segments"):
        stickslip.continuation(segments=0, **kw)
