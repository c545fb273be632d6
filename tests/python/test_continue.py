"""`stickslip continue`: the branches of the sliding model against their
known special points, the file's layout, bad input and the help.

Known answers (tests/cont has the library's own tests on analytic systems):
  equilibria  the branch from V0 = 0.05 down to 0.02 loses stability at the
              Hopf point V0* = sqrt(alpha / (3 beta)), where fk'(V0) = 0
              removes the only damping (all four pairs cross at once).
              Located within locate_tol + newton_tol: ss_continue.h's bound
              |p - p*| <= locate_tol |t_p| + newton_tol, |t_p| <= 1 (t is
              a unit tangent), the eigenvalues exact up to rounding here
              (the analytic Jacobian, no integration).
  orbits      the period-1 orbit found by the attractor search at V0 = 0.02,
              continued down to 0.0155, loses stability once, at a
              Neimark-Sacker point near 0.015757 (tests/cont/
              test_cont_orbits); the command must find it between 0.0155
              and 0.0160 with a complex pair on the unit circle.
Defects caught: the parameter written under another name or without units,
stability or n_unstable not what the written multipliers say, a special
point placed outside the pair of branch points it claims to lie between,
the Hopf point misclassified or off, an orbit branch without its NS point,
bad input that runs anyway or leaves a file, an interrupt that leaves one.
"""
import math
import os
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

UNIT_WORDS = {"tau", "1/tau", "rad", "rad/tau", "1", "s"}


def _s(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def check_layout(f, kind):
    """Every dataset has units from the vocabulary; states have columns."""
    names = []
    f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
    assert names
    for n in names:
        d = f[n]
        assert "units" in d.attrs, f"{n} has no units"
        u = d.attrs["units"]
        units = [_s(x) for x in np.atleast_1d(u)]
        assert set(units) <= UNIT_WORDS, (n, units)
    g = f["continuation"]
    for name in ("x", "points/x"):
        cols = [_s(c) for c in g[name].attrs["columns"]]
        assert cols == ["X1", "Y1", "phi", "X2", "V1", "Z1", "omega", "V2"]
        assert [_s(u) for u in g[name].attrs["units"]] == \
            ["1", "1", "rad", "1", "1/tau", "1/tau", "rad/tau", "1/tau"]
    assert _s(g["v0"].attrs["units"]) == "1/tau"
    assert _s(f.attrs["kind"]) == "continuation"
    assert _s(f.attrs["continued_parameter"]) == "v0"
    assert math.isnan(f.attrs["v0"])          # it varies along the branch
    assert _s(g.attrs["branch"]) == kind
    for a in ("command_line", "stickslip_version", "source_revision", "alpha", "beta"):
        assert a in f.attrs, a


def check_consistent(g, ev, unstable_test):
    """n_unstable and stable recomputed from the written eigenvalues; each
    special point lies between the two branch points it names."""
    p = g["v0"][()]
    re, im = g[ev + "_re"][()], g[ev + "_im"][()]
    nu = g["n_unstable"][()]
    assert len(p) == len(nu) == re.shape[0] >= 2
    np.testing.assert_array_equal(nu, unstable_test(re, im).sum(axis=1))
    np.testing.assert_array_equal(g["stable"][()], (nu == 0).astype(int))
    after = g["points/after"][()]
    pp = g["points/v0"][()]
    for a, v in zip(after, pp):
        lo, hi = sorted((p[a], p[a + 1]))
        assert lo <= v <= hi, (a, v, lo, hi)
        assert nu[a] != nu[a + 1]


def test_equilibria_hopf(run, tmp_path):
    out = tmp_path / "eq.h5"
    r = run("continue", "--from", 0.05, "--to", 0.02, "-o", out)
    assert r.returncode == 0, r.stderr
    assert "Hopf" in r.stdout and "parameter bound" in r.stdout
    with h5py.File(out) as f:
        check_layout(f, "equilibria")
        g = f["continuation"]
        check_consistent(g, "eigenvalues", lambda re, im: re > 0)
        types = [_s(t) for t in g["points/type"].attrs["names"]]
        assert types == ["Hopf"], types
        vstar = math.sqrt(f.attrs["alpha"] / (3 * f.attrs["beta"]))
        tol = g.attrs["locate_tol"] + g.attrs["newton_tol"]   # ss_continue.h's bound
        assert abs(g["points/v0"][0] - vstar) <= tol, (g["points/v0"][0], vstar, tol)
        assert abs(vstar - 0.03495905) < 1e-8          # the value the issue quotes
        # the crossing pair is on the imaginary axis there
        assert abs(g["points/ev_re"][0]) < 1e-6 and g["points/ev_im"][0] != 0
        p, nu = g["v0"][()], g["n_unstable"][()]
        assert (nu[p > vstar] == 0).all() and (nu[p < vstar] > 0).all()
        assert p[0] == 0.05 and p[-1] == 0.02 and _s(g.attrs["end"]) == "parameter bound"
        assert (g["period"][()] == 0).all()


def test_orbits_neimark_sacker(run, tmp_path):
    out = tmp_path / "orb.h5"
    t0 = time.monotonic()
    r = run("continue", "--branch", "orbit", "--from", 0.02, "--to", 0.0155, "-q", "-o", out)
    wall = time.monotonic() - t0
    assert r.returncode == 0, r.stderr
    assert r.stdout == "" and r.stderr == ""     # -q: nothing on either
    with h5py.File(out) as f:
        check_layout(f, "periodic")
        g = f["continuation"]
        check_consistent(g, "multipliers", lambda re, im: np.hypot(re, im) > 1)
        assert g["multipliers_re"].shape[1] == 7     # n - 1: no trivial multiplier
        types = [_s(t) for t in g["points/type"].attrs["names"]]
        assert types == ["Neimark-Sacker"], types
        v = g["points/v0"][0]
        assert 0.0155 < v < 0.0160, v
        mu = math.hypot(g["points/ev_re"][0], g["points/ev_im"][0])
        # |mu| = 1 within 1e-6: the bracket (locate_tol) times |d|mu|/dV0| ~ 2
        # plus the maps' error ~1e3 orbit_rtol = 1e-8 (test_cont_orbits.c)
        assert abs(mu - 1) < 1e-6 and g["points/ev_im"][0] != 0
        assert g.attrs["crossings"] == 1 and (g["period"][()] > 0).all()
        assert _s(f.attrs["method"]) == "rk8pd"
    print(f"orbit branch 0.02 -> 0.0155: NS at {v:.9f}, {wall:.1f} s wall")


@pytest.mark.parametrize("args, words", [
    (["--branch", "foo"], ["--branch", "equilibrium or orbit"]),
    (["--from", "0.02", "--to", "0.02"], ["--from", "--to", "different"]),
    (["--ds", "-1"], ["--ds", "> 0"]),
    (["--ds", "0.5"], ["--ds", "(1e-09, 0.01]"]),
    (["--max-points", "1"], ["--max-points", "2..1e7"]),
    (["--newton-tol", "2"], ["--newton-tol", "(0, 1)"]),
    (["--max-halvings", "1001"], ["--max-halvings", "0..1000"]),
    (["--max-halvings", "-1"], ["--max-halvings", "0..1000"]),
    (["--orbit-rtol", "1e-3"], ["--orbit-rtol", "[1e-14, 1e-6]"]),
    (["--param", "zz"], ["--param", "unknown parameter 'zz'"]),
    (["--param", "eps", "--from", "1e-4"], ["--param eps", "--from and --to"]),
    (["--param", "eps", "--from", "0", "--to", "1e-4"], ["--from", "> 0"]),
    (["--v0", "0.03"], ["--v0", "--from"]),
    (["--crossings", "2"], ["--crossings", "--start y0"]),
    (["--max-period", "10"], ["--max-period", "orbit"]),
    (["--switch-pd"], ["--switch-pd", "orbit"]),
    (["--segments", "2"], ["--segments", "orbit"]),
    (["--branch", "orbit", "--segments", "0"], ["--segments", "1..1000"]),
    (["--method", "rk4"], ["--method", "do not apply"]),
    (["--from", "0.05", "extra"], ["extra"]),
])
def test_bad_input(run, tmp_path, args, words):
    out = tmp_path / "bad.h5"
    r = run("continue", *args, "-o", out)
    assert r.returncode == 2, (args, r.returncode, r.stderr)
    for w in words:
        assert w in r.stderr, (w, r.stderr)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_corrector_failure_exits_3_and_says_where(run, tmp_path):
    """A step that cannot converge above --ds-min ends the branch in a
    failure: the points so far are written (end 'failure', its message),
    the message names the last point's parameter and state and why, and
    the exit status is 3 (it was 0, as if the branch had reached --to).
    Steps >= 6e-3 in (x, V0) cannot cross the Hopf point, where all four
    pairs cross at once (ss_continue.h refuses more than a pair in one step
    longer than 10 locate_tol), so the corrector fails above ds_min there."""
    out = tmp_path / "fail.h5"
    r = run("continue", "--from", 0.05, "--to", 0.02, "--ds", 1e-2, "--ds-min", 6e-3, "-o", out)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "The branch ended: failure." in r.stdout
    err = r.stderr
    assert "ended in a failure" in err and "fell below ds_min" in err, err
    assert "state (X1 = " in err and "V2 = " in err, err
    with h5py.File(out) as f:
        g = f["continuation"]
        assert _s(g.attrs["end"]) == "failure"
        p = g["v0"][()]
        assert f"at v0 = {p[-1]:.10g}" in err, (p[-1], err)
        x = g["x"][-1]
        assert f"X1 = {x[0]:.10g}" in err, (x[0], err)
        assert "fell below ds_min" in _s(g.attrs["end_message"])
        assert p[-1] > math.sqrt(f.attrs["alpha"] / (3 * f.attrs["beta"]))   # before the Hopf


def test_max_halvings_written(run, tmp_path):
    """--max-halvings is the branch's setting in the file (default 4,
    ss_continue.h); the cap itself is tested in test_cont_equilibria.c and
    test_api_continuation.py."""
    for args, want in (([], 4), (["--max-halvings", "0"], 0), (["--max-halvings", "7"], 7)):
        out = tmp_path / f"mh{want}.h5"
        r = run("continue", "--from", 0.05, "--to", 0.045, *args, "-q", "-o", out)
        assert r.returncode == 0, r.stderr
        with h5py.File(out) as f:
            assert f["continuation"].attrs["max_halvings"] == want


def test_switch_pd(run, tmp_path):
    """--switch-pd on the 8-crossing orbit at V0 = 0.032, continued down:
    the branch loses stability at a period doubling (0.03198007, the
    bench's), and the doubled branch starts there: /continuation_doubled
    with 16 crossings, its first point's period twice the period at the
    point (within 1e-6 relative: that point is ds = 1e-4 of arclength off,
    its V0 3.2e-8 off, where the doubled period moves by |dT2/dV0| ~ 2e3
    (twice the base branch's slope) times that, 6e-5 = 1.6e-7 relative;
    measured 7.2e-5), every period within 1e-3 relative of it (the branch
    moves on; 3.7e-5 over its first 6 points), its first point ds (within 10 %) from the point's state along the
    critical eigenvector while its V0 moves only to second order (< 1e-2
    ds), where the base branch, at its own slope, would be within 0.1 ds
    of the point's state (measured 0.014 ds): so the doubled branch, not the base one.  (The
    doubled branch itself is checked against an explicit one in
    test_cont_orbits.c.)"""
    out = tmp_path / "pd.h5"
    r = run("continue", "--branch", "orbit", "--from", 0.032, "--to", 0.025,
            "--stop-at-instability", "--switch-pd", "--max-points", 6, "-o", out)
    assert r.returncode in (0, 3), r.stderr
    assert "The doubled branch, from the period doubling at v0 = 0.0319800" in r.stdout
    assert "16 crossings a period" in r.stdout
    with h5py.File(out) as f:
        g, d = f["continuation"], f["continuation_doubled"]
        check_layout(f, "periodic")
        ip = int(d.attrs["from_point"])
        assert _s(g["points/type"].attrs["names"][ip] if g["points/type"].attrs["names"].ndim
                  else g["points/type"].attrs["names"]) == "period doubling"
        p_pd, x_pd, t_pd = g["points/v0"][ip], g["points/x"][ip], g["points/period"][ip]
        assert d.attrs["from_crossings"] == g.attrs["crossings"] == 8
        assert d.attrs["crossings"] == 16 and d.attrs["p0"] == p_pd
        per = d["period"][()]
        assert abs(per[0] - 2 * t_pd) < 1e-6 * 2 * t_pd, (per[0], t_pd)
        assert np.all(np.abs(per - 2 * t_pd) < 1e-3 * 2 * t_pd), (per, t_pd)
        ds = g.attrs["ds_first"]
        p1, x1 = d["v0"][0], d["x"][0]
        dist = np.linalg.norm(np.r_[x1 - x_pd, p1 - p_pd])
        assert ds <= dist <= 1.1 * ds, (dist, ds)
        assert abs(p1 - p_pd) < 1e-2 * ds, (p1, p_pd)
        a = int(g["points/after"][ip])
        slope = np.linalg.norm(g["x"][a + 1] - g["x"][a]) / abs(g["v0"][a + 1] - g["v0"][a])
        assert slope * abs(p1 - p_pd) < 0.1 * ds, (slope, p1 - p_pd)
        assert d["n_unstable"].shape == d["v0"].shape and len(d["v0"]) >= 2


def test_stop_at_instability(run, tmp_path):
    """--stop-at-instability ends the equilibrium branch at the Hopf point
    V0* (its first loss of stability; located within the bound of
    test_equilibria_hopf): end 'lost stability', exit 0, the last point the
    first unstable one (8 unstable: the four pairs at once), every earlier
    point stable, the file's stop_at_instability = 1.  Without the option
    the same run goes on to --to and the file has no such attribute.
    Catches a stop that is not written, ends before the point is located,
    or fires without the option."""
    out = tmp_path / "stop.h5"
    r = run("continue", "--from", 0.05, "--to", 0.02, "--stop-at-instability", "-o", out)
    assert r.returncode == 0, r.stderr
    assert "The branch ended: lost stability." in r.stdout
    with h5py.File(out) as f:
        g = f["continuation"]
        check_consistent(g, "eigenvalues", lambda re, im: re > 0)
        assert _s(g.attrs["end"]) == "lost stability"
        assert g.attrs["stop_at_instability"] == 1
        vstar = math.sqrt(f.attrs["alpha"] / (3 * f.attrs["beta"]))
        tol = g.attrs["locate_tol"] + g.attrs["newton_tol"]   # ss_continue.h's bound
        assert [_s(t) for t in g["points/type"].attrs["names"]] == ["Hopf"]
        assert abs(g["points/v0"][0] - vstar) <= tol
        p, nu = g["v0"][()], g["n_unstable"][()]
        assert g["points/after"][0] == len(p) - 2       # the loss is the last step
        assert nu[-1] == 8 and (nu[:-1] == 0).all() and 0.02 < p[-1] < vstar
    out2 = tmp_path / "on.h5"
    r = run("continue", "--from", 0.05, "--to", 0.02, "-q", "-o", out2)
    assert r.returncode == 0, r.stderr
    with h5py.File(out2) as f:
        g = f["continuation"]
        assert _s(g.attrs["end"]) == "parameter bound" and g["v0"][-1] == 0.02
        assert "stop_at_instability" not in g.attrs
    r = run("continue", "--help")
    assert "--stop-at-instability" in r.stdout


def test_legitimate_ends_exit_0(run, tmp_path):
    """--max-points is a stop the user asked for, not a failure."""
    r = run("continue", "--from", 0.05, "--to", 0.02, "--max-points", 3, "-o", tmp_path / "m.h5")
    assert r.returncode == 0, r.stderr
    assert "The branch ended: max points." in r.stdout


def test_max_period_spellings(run, tmp_path):
    """--max-period-time is the option; --max-period, the old spelling
    (a time here, crossings in lyapunov), still works with a warning."""
    r = run("continue", "--max-period-time", 10, "-o", tmp_path / "a.h5")
    assert r.returncode == 2 and "--max-period-time applies to --branch orbit" in r.stderr
    r = run("continue", "--max-period", 10, "-o", tmp_path / "b.h5")
    assert r.returncode == 2 and "deprecated" in r.stderr and "--max-period-time" in r.stderr
    assert list(tmp_path.iterdir()) == []
    r = run("continue", "--help")
    assert "--max-period-time T" in r.stdout and "deprecated" in r.stdout


def test_first_point_wrong_kind(run, tmp_path):
    """At V0 = 0.05 the attractor is the stable equilibrium: an orbit branch
    cannot start there, and says which branch to ask for."""
    out = tmp_path / "x.h5"
    r = run("continue", "--branch", "orbit", "--from", 0.05, "--to", 0.04, "-q", "-o", out)
    assert r.returncode == 3, r.stderr
    assert "fixed point" in r.stderr and "--branch equilibrium" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_sigint_leaves_no_file(exe, tmp_path):
    out = tmp_path / "int.h5"
    p = subprocess.Popen([exe, "continue", "--branch", "orbit", "--from", "0.02", "--to", "0.001",
                          "-o", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    time.sleep(1.0)     # inside the attractor search (~3 s at V0 = 0.02)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "interrupted" in err
    assert list(tmp_path.iterdir()) == []


def test_help(run):
    r = run("continue", "--help")
    assert r.returncode == 0 and r.stderr == ""
    for w in ("Usage: stickslip continue", "--branch", "--param", "--from", "--to", "--start",
              "--ds", "--max-points", "--max-period-time", "--orbit-rtol", "-o, --output",
              "Exit status", "a1 a2"):
        assert w in r.stdout, w
    assert max(len(line) for line in r.stdout.splitlines()) <= 79
    top = run("--help")
    assert "continue" in top.stdout


def test_equilibria_eigenvalues_agree_with_fixed_point(run, tmp_path):
    """The branch's eigenvalues at sampled V0 against `stickslip fixed-point`
    at the same V0, its root found independently from its default guess
    (zero), not from the branch's state.  Bound (Bauer-Fike): every
    eigenvalue of J(x) lies within cond(V) ||J(x) - J(y)||_2 of one of J(y)
    (V: J(y)'s eigenvectors, x the branch's state, y fixed-point's), plus
    each eigensolver's backward error, <= 10 n eps ||J|| per side (LAPACK's
    dgeev is backward stable with a modest multiple of n eps).  The states
    agree within the corrector's newton_tol (the branch's accepted Newton
    step; fixed-point converges to a residual of 1e-14).  Defects caught:
    eigenvalues of another point or parameter written at a point (an
    off-by-one between the corrector's state and the stored one), a Jacobian
    at a stale parameter value (set_param not applied before analysing),
    the stability count not that of the eigenvalues."""
    import stickslip
    out = tmp_path / "eq.h5"
    assert run("continue", "--from", 0.05, "--to", 0.02, "-q", "-o", out).returncode == 0
    with h5py.File(out) as f:
        g = f["continuation"]
        p, x = g["v0"][()], g["x"][()]
        ev = g["eigenvalues_re"][()] + 1j * g["eigenvalues_im"][()]
        nu = g["n_unstable"][()]
        newton_tol = g.attrs["newton_tol"]
    after = int(h5py.File(out)["continuation/points/after"][0])
    picks = sorted({0, len(p) // 4, after, after + 1, (3 * len(p)) // 4, len(p) - 1})
    eps = np.finfo(float).eps
    for i in picks:
        fp = tmp_path / f"fp{i}.h5"
        r = run("fixed-point", "--v0", repr(float(p[i])), "-q", "-o", fp)
        assert r.returncode == 0, r.stderr
        with h5py.File(fp) as f:
            y = f["fixed_point/y"][()]
            want = f["fixed_point/eigenvalues_re"][()] + 1j * f["fixed_point/eigenvalues_im"][()]
        assert np.max(np.abs(y - x[i])) <= newton_tol, (i, y, x[i])
        m = stickslip.Model(v0=float(p[i]))
        jx, jy = m.jacobian(x[i]), m.jacobian(y)
        _, vecs = np.linalg.eig(jy)
        bound = np.linalg.cond(vecs) * (np.linalg.norm(jx - jy, 2)
                                        + 2 * 10 * 8 * eps * np.linalg.norm(jy, 2))
        for lam in ev[i]:
            d = np.min(np.abs(want - lam))
            assert d <= bound, f"V0 = {p[i]!r}: eigenvalue {lam} is {d:.3g} from fixed-point's " \
                               f"{want} (bound {bound:.3g})"
        assert nu[i] == int(np.sum(want.real > 0)), (i, nu[i], want)
