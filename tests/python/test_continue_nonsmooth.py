"""`stickslip continue --model nonsmooth`: the limit eps -> 0's branches
(tests/analyses/test_cont_nonsmooth.c has the library's known answers: a
stick-slip belt oscillator in closed form, the fixed-point and orbit
solvers along the model's branches).

Here, on the command and the package:
  equilibria  the limit's steady sliding from V0 = 0.05 to 0.02 equals
              `fixed-point --model nonsmooth` at sampled points (the state
              within newton_tol 1e-9 of the corrector: the point is a root
              to that step; the eigenvalues within 1e-8, the eigenvalue
              condition ~10 times that) and its Hopf point is the smooth
              model's (`continue` at eps = 1e-4): the fields differ by
              1 - tanh(V0/eps) ~ exp(-700) there, so the two locations agree
              within twice the location's own bound, 2 (locate_tol +
              newton_tol).
  orbits      stable points of the period-1 branch (A of V0 = 0.025) and
              of the period-5 branch (B of V0 = 0.015, from the eps = 1e-4
              attractor) are what the limit's Fig. 5 sweep (`bifurcation
              --model nonsmooth` from the zero state) lands on, at V0 values
              where that branch is the only stable one the zero state finds:
              every kept section point on the orbit's points within 2e-7.
              The sweep's section accuracy at its rtol 1e-9 is 4.4e-10 per
              section (bench/nonsmooth.py), amplified by 1 / (1 - |mu_1|)
              ~ 140 on these weakly stable orbits (|mu_1| = 0.993) to ~6e-8;
              the residual transient after 5000 crossings, 0.993^5000 ~ 1e-15
              (B: 5000 crossings take ~1e5 tau, hence --max-time 3e5),
              is nothing; the branch's own point is within ~newton_tol 1e-8;
              1e-6 leaves a factor 10 for the amplification's estimate.
  switch-pd   the doubled branch at B's period doubling is of 10 crossings,
              its point returns after 10 crossings and not after 5.
  the same    continuation(method='nonsmooth-dopri5') writes the command's
              file bitwise (the same library job), load() -> save() again.
  bad input   options the limit does not take: exit 2, no file.
"""
import math

import h5py
import numpy as np
import pytest

import stickslip
from api_compare import assert_same, assert_same_file, cli_file, saved


def _s(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _csv(x):
    return ",".join(repr(float(t)) for t in x)


def test_equilibria_fixed_point_and_hopf(run, tmp_path):
    out, smooth = tmp_path / "ns.h5", tmp_path / "smooth.h5"
    r = run("continue", "--model", "nonsmooth", "--from", 0.05, "--to", 0.02, "-o", out)
    assert r.returncode == 0, r.stderr
    assert "in the limit eps -> 0" in r.stdout and "Hopf" in r.stdout
    assert run("continue", "--from", 0.05, "--to", 0.02, "-q", "-o", smooth).returncode == 0
    with h5py.File(out) as f, h5py.File(smooth) as fs:
        assert _s(f.attrs["model_kind"]) == "nonsmooth" and "model_kind" not in fs.attrs
        g = f["continuation"]
        assert _s(g.attrs["mode"]) == "slip+"
        tol = 2 * (g.attrs["locate_tol"] + g.attrs["newton_tol"])
        h, hs = g["points/v0"][()], fs["continuation/points/v0"][()]
        assert len(h) == len(hs) == 1
        assert abs(h[0] - hs[0]) <= tol, (h, hs, tol)
        p, x = g["v0"][()], g["x"][()]
        ev = g["eigenvalues_re"][()] + 1j * g["eigenvalues_im"][()]
        for i in (1, len(p) // 2, len(p) - 2):
            fp = tmp_path / f"fp{i}.h5"
            guess = x[i] + 1e-4          # the solver on its own
            r = run("fixed-point", "--model", "nonsmooth", "--v0", repr(float(p[i])),
                    "--y0", _csv(guess), "-q", "-o", fp)
            assert r.returncode == 0, r.stderr
            with h5py.File(fp) as ff:
                y = ff["fixed_point/y"][()]
                e = ff["fixed_point/eigenvalues_re"][()] + 1j * ff["fixed_point/eigenvalues_im"][()]
            assert np.abs(y - x[i]).max() <= 1e-9, (p[i], np.abs(y - x[i]).max())
            assert np.abs(e - ev[i]).max() <= 1e-8, (p[i], np.abs(e - ev[i]).max())


def test_left_mode_ends_the_branch(run, tmp_path):
    out = tmp_path / "fg.h5"
    r = run("continue", "--model", "nonsmooth", "--param", "fg", "--from", 0.00529, "--to",
            -0.01, "--v0", 0.05, "-o", out)
    assert r.returncode == 0, r.stderr          # a result: the limit's equilibrium ends there
    assert "left its mode" in r.stdout and "leaves its mode slip+" in r.stdout
    with h5py.File(out) as f:
        g = f["continuation"]
        assert _s(g.attrs["end"]) == "left its mode"
        assert "free" in _s(g.attrs["end_message"])
        x, fg = g["x"][-1], g["fg"][-1]
        assert fg - f.attrs["e1"] * x[1] + f.attrs["e2"] * x[2] > 0   # still in contact


def _fig5_points(run, tmp_path, name, values):
    out = tmp_path / f"{name}.h5"
    r = run("bifurcation", "--model", "nonsmooth", "--values",
            ",".join(repr(float(v)) for v in values), "--skip", 5000, "--keep", 10, "--max-time", 3e5, "-q",
            "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        y, kept = f["bifurcation/y"][()], f["bifurcation/kept"][()]
    return [y[i, :kept[i]] for i in range(len(values))]


def _orbit_points(run, tmp_path, name, v, x, k):
    out = tmp_path / f"{name}.h5"
    r = run("section", "--model", "nonsmooth", "--v0", repr(float(v)), "--y0", _csv(x),
            "--skip", 0, "--keep", k, "--rtol", 1e-11, "--atol", 1e-13, "-q", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        return f["section/y"][()]


@pytest.fixture(scope="module")
def b_start(tmp_path_factory, run):
    """B of V0 = 0.015: the smooth model's (eps = 1e-4) zero state after 1000
    crossings, where the limit stays (test_nonsmooth_multistable.c)."""
    d = tmp_path_factory.mktemp("b")
    r = run("section", "--v0", 0.015, "--skip", 999, "--keep", 1, "-q", "-o", d / "s.h5")
    assert r.returncode == 0, r.stderr
    with h5py.File(d / "s.h5") as f:
        return f["section/y"][-1]


def test_stable_branches_are_fig5s(run, tmp_path, b_start):
    tol = 2e-7   # see the top: the sweep's section error on weakly stable orbits
    # A: period 1, from the limit's own attractor search at 0.021
    a = tmp_path / "a.h5"
    r = run("continue", "--model", "nonsmooth", "--branch", "orbit", "--from", 0.021, "--to",
            0.0235, "-q", "-o", a)
    assert r.returncode == 0, r.stderr
    # B: period 5 at 0.015, up to its fold near 0.01575 (where A no longer exists)
    b = tmp_path / "b.h5"
    r = run("continue", "--model", "nonsmooth", "--branch", "orbit", "--from", 0.015, "--to",
            0.0157, "--y0", _csv(b_start), "-q", "-o", b)
    assert r.returncode == 0, r.stderr
    picks = []
    with h5py.File(a) as f:
        g = f["continuation"]
        assert g.attrs["crossings"] == 1 and _s(f.attrs["method"]) == "nonsmooth-dopri5"
        p, x, st = g["v0"][()], g["x"][()], g["stable"][()]
        assert st.all()
        picks += [("A", p[i], x[i], 1) for i in (2, len(p) - 2)]
    with h5py.File(b) as f:
        g = f["continuation"]
        assert g.attrs["crossings"] == 5
        p, x, st = g["v0"][()], g["x"][()], g["stable"][()]
        ok = np.flatnonzero((st == 1) & (p > 0.0153) & (p < 0.0156))
        assert len(ok) >= 2, p
        picks += [("B", p[i], x[i], 5) for i in (ok[0], ok[-1])]
    sweep = _fig5_points(run, tmp_path, "fig5", [v for _, v, _, _ in picks])
    for (name, v, x, k), kept in zip(picks, sweep):
        orbit = _orbit_points(run, tmp_path, f"{name}{v}", v, x, k)
        assert np.abs(orbit[-1] - x).max() <= 1e-8       # the branch's point closes after k
        assert len(kept) == 10, (name, v, len(kept))
        d = max(np.abs(orbit - y).max(axis=1).min() for y in kept)
        print(f"{name} at V0 = {v:.9f}: the sweep's points within {d:.3g} of the orbit")
        assert d <= tol, (name, v, d)


def test_switch_pd(run, tmp_path, b_start):
    out = tmp_path / "pd.h5"
    r = run("continue", "--model", "nonsmooth", "--branch", "orbit", "--from", 0.015, "--to",
            0.0147, "--y0", _csv(b_start), "--switch-pd", "--max-points", 40, "-q", "-o", out)
    assert r.returncode in (0, 3), r.stderr      # the doubled branch may end in a failure
    with h5py.File(out) as f:
        g, d = f["continuation"], f["continuation_doubled"]
        names = [_s(t) for t in np.atleast_1d(g["points/type"].attrs["names"])]
        w = int(d.attrs["from_point"])
        assert names[w] == "period doubling" and d.attrs["crossings"] == 10
        v, x = d["v0"][0], d["x"][0]
        assert abs(v - g["points/v0"][w]) < 1e-3
    y = _orbit_points(run, tmp_path, "dbl", v, x, 10)
    assert np.abs(y[9] - x).max() <= 1e-7                # closes after 10 ...
    assert np.abs(y[4] - x).max() > 1e-5                 # ... and not after 5: doubled


def test_package_writes_the_commands_file(exe, tmp_path):
    c = stickslip.continuation(span=(0.05, 0.03), method="nonsmooth-dopri5")
    assert c.settings["model"] == "nonsmooth" and [p.type for p in c.points] == ["Hopf"]
    f = cli_file(exe, tmp_path, "cli", "continue", "--model", "nonsmooth", "--from", "0.05",
                 "--to", "0.03")
    assert_same(c.x, f, "continuation/x")
    assert_same_file(f, saved(c, tmp_path))
    o = stickslip.continuation(branch="orbit", span=(0.02, 0.0205), method="nonsmooth-dopri5")
    fo = cli_file(exe, tmp_path, "clio", "continue", "--model", "nonsmooth", "--branch", "orbit",
                  "--from", "0.02", "--to", "0.0205")
    assert o.crossings == 1 and o.eigenvalues.shape[1] == 7
    for name, arr in (("v0", o.values), ("x", o.x), ("period", o.period),
                      ("multipliers_re", o.eigenvalues.real)):
        assert_same(arr, fo, f"continuation/{name}")
    assert_same_file(fo, saved(o, tmp_path, "apio"))
    back = stickslip.load(fo)
    assert back.settings["model"] == "nonsmooth"
    assert_same_file(fo, saved(back, tmp_path, "again"))


def test_package_start_from_a_limit_fixed_point_file(run, tmp_path):
    fp = tmp_path / "fp.h5"
    assert run("fixed-point", "--model", "nonsmooth", "--v0", 0.05, "-q", "-o",
               fp).returncode == 0
    c = stickslip.continuation(start=stickslip.load(fp), span=(0.05, 0.04))
    assert c.settings["model"] == "nonsmooth"          # implied by the file's model_kind
    with pytest.raises(ValueError, match="method"):
        stickslip.continuation(span=(0.05, 0.04), method="rk4")


@pytest.mark.parametrize("args, words", [
    (["--eps", "1e-4"], ["--eps", "no smoothing"]),
    (["--paper-method"], ["--paper-method", "own integrator"]),
    (["--method", "rk4"], ["--method", "do not apply"]),
    (["--jacobian", "fd"], ["--jacobian"]),
    (["--model", "limit"], ["--model", "smooth or nonsmooth"]),
    # multiple shooting is the smooth model's (continue_shoot.c); the
    # library's job check refuses it for the limit
    (["--branch", "orbit", "--segments", "4"], ["segments = 4", "single shooting"]),
])
def test_bad_input(run, tmp_path, args, words):
    out = tmp_path / "bad.h5"
    r = run("continue", "--model", "nonsmooth", *args, "-o", out)
    assert r.returncode == 2, (args, r.returncode, r.stderr)
    for w in words:
        assert w in r.stderr, (w, r.stderr)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_plot_draws_the_limits_branches(run, tmp_path):
    """python -m stickslip.plot.continuation reads a limit's file as any branch."""
    import subprocess
    import sys
    eq, orb, png = tmp_path / "eq.h5", tmp_path / "orb.h5", tmp_path / "fig.png"
    assert run("continue", "--model", "nonsmooth", "--from", 0.05, "--to", 0.03, "-q", "-o",
               eq).returncode == 0
    assert run("continue", "--model", "nonsmooth", "--branch", "orbit", "--from", 0.02, "--to",
               0.0205, "-q", "-o", orb).returncode == 0
    r = subprocess.run([sys.executable, "-m", "stickslip.plot.continuation", str(eq), str(orb),
                        "--var", "X1", "-o", str(png)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_failure_at_a_lost_stick_phase_says_so(run, tmp_path):
    """The limit's period-1 orbit (A of V0 = 0.025) sticks once a period up to
    V0 ~ 0.03237, where its stick phase vanishes and it becomes pure slip: the
    return map is not smooth across that, the corrector cannot pass, and the
    failure's message says that the switches changed (2, one into stick, at
    the last point; none beyond)."""
    out = tmp_path / "a.h5"
    r = run("continue", "--model", "nonsmooth", "--branch", "orbit", "--from", 0.025, "--to",
            0.034, "-q", "-o", out)   # the search finds A at 0.025 (not at 0.031: band C)
    assert r.returncode == 3, r.stderr
    assert "the orbit's modes differ there: 2 switches (1 into stick)" in r.stderr, r.stderr
    assert "0 (0) at the last try" in r.stderr
    with h5py.File(out) as f:
        g = f["continuation"]
        assert _s(g.attrs["end"]) == "failure" and 0.0323 < g["v0"][-1] < 0.0325
        assert "modes differ" in _s(g.attrs["end_message"])
