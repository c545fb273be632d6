"""The nonsmooth limit on the command line (--model nonsmooth, docs/nonsmooth.md).

Catches: the option not reaching the library (a smooth run written as the limit), a
file that does not say which model it holds, the limit accepted where it is not
implemented or with options it cannot honour (and then a half-written file), the
trajectory's friction column of the wrong model, and the limit not being the limit
of the smooth model (the convergence test).
"""
import h5py
import numpy as np
import pytest


def _section(run, tmp_path, name, *args):
    out = tmp_path / name
    r = run("section", "-q", *args, "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        return f["section/y"][:], dict(f.attrs)


def test_section_file_says_nonsmooth(run, tmp_path):
    y, attrs = _section(run, tmp_path, "lim.h5", "--model", "nonsmooth", "--keep", "5",
                        "--skip", "10")
    assert attrs["model_kind"] == b"nonsmooth" or attrs["model_kind"] == "nonsmooth"
    assert attrs["method"] in (b"nonsmooth-dopri5", "nonsmooth-dopri5")
    assert y.shape == (5, 8)
    # the smooth model's files carry no model_kind (their layout is unchanged)
    _, sattrs = _section(run, tmp_path, "sm.h5", "--keep", "5", "--skip", "10")
    assert "model_kind" not in sattrs


@pytest.mark.parametrize("args, words", [
    (["section", "--model", "nonsmooth", "--eps", "1e-3"], "--eps"),
    (["section", "--model", "nonsmooth", "--method", "rk4"], "--method"),
    (["section", "--model", "nonsmooth", "--paper-method"], "--paper-method"),
    (["section", "--model", "nonsmooth", "--jacobian", "fd"], "--jacobian"),
    (["section", "--model", "sticky"], "smooth or nonsmooth"),
    (["lyapunov", "--model", "nonsmooth", "--method", "rk4"], "--method"),
    (["lyapunov-sweep", "--model", "nonsmooth", "--values", "0.002", "--method", "rk4"],
     "--method"),
    (["lyapunov", "--model", "nonsmooth", "--eps", "1e-5"], "--eps"),
    # the limit's QR gives 7 exponents whatever --last says (lambda_8 is the rule's)
    (["lyapunov", "--model", "nonsmooth", "--last", "qr", "--target-stderr", "1e-3",
      "--target-exponents", "8"], "1..7"),
    (["fixed-point", "--model", "nonsmooth", "--eps", "1e-3"], "--eps"),
    (["continue", "--model", "nonsmooth", "--eps", "1e-3"], "--eps"),
    (["bifurcation", "--model", "nonsmooth", "--param", "eps", "--from", "1e-4", "--to",
      "1e-3", "--n", "2"], "no eps to sweep"),
])
def test_refused(run, tmp_path, args, words):
    out = tmp_path / "x.h5"
    r = run(*args, "-o", out)
    assert r.returncode == 2, r.stderr
    assert words in r.stderr
    assert not out.exists()


def test_trajectory_friction_of_the_limit(run, tmp_path):
    out = tmp_path / "t.h5"
    r = run("trajectory", "-q", "--model", "nonsmooth", "--t-end", "300", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        y, fr, n = f["trajectory/y"][:], f["trajectory/friction"][:], f["trajectory/normal_force"][:]
        mu0, v0 = f.attrs["mu0"], f.attrs["v0"]
    stick = y[:, 7] == v0          # the integrator holds V2 = V0 bit for bit
    assert stick.mean() > 0.1      # the run sticks (37 % of the time at V0 = 0.015)
    # sticking: F = -A within the cone; 1e-12: the cone's edge is located to the
    # integration tolerance (rtol 1e-10 on values ~0.1)
    a = y[:, 0] + y[:, 2] - y[:, 3]
    assert np.allclose(fr[stick], -a[stick], rtol=0, atol=1e-15)
    assert np.all(np.abs(fr[stick]) <= mu0 * n[stick] + 1e-12)
    # no contact: no friction
    assert np.all(fr[n <= 0] == 0)
    # slipping: |F| = N |mu0 sign u - alpha u + beta u^3|, the limit's, not tanh's
    slip = ~stick & (n > 0)
    u = v0 - y[slip, 7]
    want = n[slip] * (0.8 * np.sign(u) - 15.59 * u + 4252.12 * u ** 3)
    assert np.allclose(fr[slip], want, rtol=1e-14, atol=1e-17)


def test_bifurcation_nonsmooth(run, tmp_path):
    out = tmp_path / "b.h5"
    r = run("bifurcation", "-q", "--model", "nonsmooth", "--from", "0.01", "--to", "0.02",
            "--n", "3", "--skip", "50", "--keep", "20", "--threads", "2", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["model_kind"] in (b"nonsmooth", "nonsmooth")
        assert np.all(np.isfinite(f["bifurcation/y"][:]))


def _hausdorff(a, b):
    d = np.max(np.abs(a[:, None, :] - b[None, :, :]), axis=2)
    return max(d.min(axis=1).max(), d.min(axis=0).max())


def test_smooth_converges_to_the_limit(run, tmp_path):
    """As eps -> 0 the smooth model's section at V0 = 0.015 (150 points after 1000)
    approaches the limit's: measured (bench/nonsmooth.py) Hausdorff distances 1.0e-2
    (eps 1e-3), 1.0e-2 (1e-4: another orbit, 5 points against the limit's 10), 6.6e-4
    (1e-5), 7.7e-5 (1e-6), so the rate between 1e-5 and 1e-6 is 0.93 (a little below
    first order), d / eps = 66 and 77.  Each section is accurate to ~1e-9 (dopri5-exp
    rtol 1e-9, the limit at rtol 1e-11), 1e-5 of the distances, so the rate is
    reproducible to ~1e-4: the band [0.8, 1.1] allows for other compilers and libms
    while failing a limit that is not the smooth model's (rate ~0) or a wrong one."""
    lim, _ = _section(run, tmp_path, "lim.h5", "--model", "nonsmooth", "--rtol", "1e-11",
                      "--atol", "1e-13")
    d = {}
    for eps in ("1e-5", "1e-6"):
        sm, _ = _section(run, tmp_path, f"sm{eps}.h5", "--eps", eps)
        d[eps] = _hausdorff(sm, lim)
    rate = np.log10(d["1e-5"] / d["1e-6"])
    assert 0.8 <= rate <= 1.1, (d, rate)
    # the constant at first order, d / eps: measured 66 (1e-5) and 77 (1e-6);
    # within a factor 2 of them
    assert 33 <= d["1e-5"] / 1e-5 <= 154 and 33 <= d["1e-6"] / 1e-6 <= 154, d
    # the 10 points of the limit's orbit (to 1e-6) at both eps
    assert len(np.unique(np.round(lim[:, 0], 6))) == 10


# ---- the Python package: method="nonsmooth-dopri5" is --model nonsmooth ------

def test_api_equals_cli(exe, tmp_path):
    """stickslip.trajectory/section/bifurcation with method='nonsmooth-dopri5' give the
    program's --model nonsmooth arrays bitwise and save its file (the engine builds the
    limit's system from the type, as the program does)."""
    import stickslip
    from api_compare import assert_same, assert_same_file, cli_file, saved

    r = stickslip.trajectory(t_end=60.0, method="nonsmooth-dopri5")
    f = cli_file(exe, tmp_path, "t", "trajectory", "--t-end", "60", "--model", "nonsmooth")
    for name in ("t", "y", "normal_force", "friction"):
        assert_same(getattr(r, name), f, f"trajectory/{name}")
    assert_same_file(f, saved(r, tmp_path))
    r = stickslip.section(skip=20, keep=8, method="nonsmooth-dopri5")
    f = cli_file(exe, tmp_path, "s", "section", "--skip", "20", "--keep", "8", "--model",
                 "nonsmooth")
    assert_same(r.y, f, "section/y")
    assert_same_file(f, saved(r, tmp_path, "s2"))
    r = stickslip.bifurcation(n=3, skip=20, keep=8, threads=2, method="nonsmooth-dopri5")
    f = cli_file(exe, tmp_path, "b", "bifurcation", "--n", "3", "--skip", "20", "--keep", "8",
                 "--threads", "2", "--model", "nonsmooth")
    assert_same(r.y, f, "bifurcation/y")
    # the limit's time average (attractor off) and its orbit (auto): the program's file
    for name, args, kw in (
            ("la", ["--v0", "0.002", "--attractor", "off", "--t-transient", "100",
                    "--t-total", "500"], dict(attractor="off", t_transient=100.0,
                                              t_total=500.0)),
            ("lo", ["--v0", "0.02"], {})):
        r = stickslip.lyapunov(stickslip.Model(v0=float(args[1])), method="nonsmooth-dopri5",
                               **kw)
        f = cli_file(exe, tmp_path, name, "lyapunov", "--model", "nonsmooth", *args)
        assert_same(r.exponents, f, "lyapunov/exponents")
        assert_same_file(f, saved(r, tmp_path, name + "2"))
    # the sweep of the limit: the program's file
    r = stickslip.lyapunov_sweep(values=[0.002, 0.025], t_transient=100, t_total=500,
                                 method="nonsmooth-dopri5")
    f = cli_file(exe, tmp_path, "ls", "lyapunov-sweep", "--model", "nonsmooth", "--values",
                 "0.002,0.025", "--t-transient", "100", "--t-total", "500")
    assert_same(r.data["exponents"], f, "lyapunov_sweep/exponents")


def test_lyapunov_of_the_limit(run, tmp_path):
    """`lyapunov --model nonsmooth`: at V0 = 0.02 the search finds the limit's period-1
    stick-slip orbit and gives its Floquet exponents (docs/nonsmooth.md's table:
    T = 7.059294, lambda_2,3 = -7.6059e-4, lambda_4,5 = -7.17888e-3, lambda_6,7 =
    -1.709271e-2, each printed to the digits given there, so within half a unit of the
    last: the exponents' own error bars are ~1e-11), lambda_8 = -inf (a stick a
    period); at V0 = 0.002 (chaotic) the time average, whose seven finite exponents
    obey the limit's sum rule: the residual is two integrations of one rk8pd system
    apart, |residual| <= 1e-8 (the C test derives the bound, 1.4e-4 at T = 5e4, and
    measures 3e-11).  Catches: the search or the average not reaching the limit (the
    smooth model's lambda_8 is ~ -1/eps, finite), a file without model_kind."""
    out = tmp_path / "o.h5"
    r = run("lyapunov", "-q", "--model", "nonsmooth", "--v0", "0.02", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["model_kind"] in (b"nonsmooth", "nonsmooth")
        lam = f["lyapunov/exponents"][:]
        g = f["lyapunov"].attrs
        assert g["period"] == pytest.approx(7.059294, abs=5e-7)
        assert g["crossings"] == 1
    assert np.isneginf(lam[7])
    for i, want, half in ((1, -7.6059e-4, 5e-9), (3, -7.17888e-3, 5e-9),
                          (5, -1.709271e-2, 5e-9)):
        assert abs(lam[i] - want) <= half and abs(lam[i + 1] - want) <= half, (i, lam)
    out = tmp_path / "a.h5"
    r = run("lyapunov", "-q", "--model", "nonsmooth", "--v0", "0.002", "--attractor", "off",
            "--t-transient", "1000", "--t-total", "5000", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert f.attrs["model_kind"] in (b"nonsmooth", "nonsmooth")
        lam = f["lyapunov/exponents"][:]
        g = f["lyapunov"].attrs
        assert abs(g["sum_rule_residual"]) <= 1e-8
        assert g["mean_divergence"] == pytest.approx(lam[:7].sum(), abs=1e-8)
    assert np.isneginf(lam[7]) and lam[0] > 0


TARGET_WIN = ["--v0", "0.002", "--attractor", "off", "--t-transient", "200", "--t-total",
              "4000", "--dt-ortho", "1"]
TARGET_RULE = ["--target-stderr", "3e-3", "--target-min-time", "500", "--target-exponents", "3"]


def test_lyapunov_target_of_the_limit(run, exe, tmp_path):
    """`lyapunov --model nonsmooth --target-stderr 3e-3` (the smooth model's stopping rule):
    at V0 = 0.002 the limit's lambda_1..3 reach standard errors <= 3e-3 before T = 4000
    (after 1447 on 2026-12-21's build; asked here: after the 500 of --target-min-time and
    before 4000), and the file is bitwise the run whose --t-total is that window, but for
    the stopping rule's own attributes.  lyapunov-sweep --model nonsmooth with the rule:
    each point is that single run.  Python: the same result and file.  Catches: the
    refusal left in one of the three doors, a stop that is not a prefix of the run, the
    sweep's record of the stop lost."""
    import stickslip
    from api_compare import assert_same, assert_same_file, cli_file, file_differences, saved

    f = cli_file(exe, tmp_path, "tg", "lyapunov", "--model", "nonsmooth", *TARGET_WIN,
                 *TARGET_RULE)
    with h5py.File(f, "r") as h:
        g = h["lyapunov"].attrs
        assert g["stopped_by"] in (b"target_stderr", "target_stderr")
        T = float(g["t_averaged"])
        assert 500 <= T < 4000 and T == int(T)
        assert np.all(h["lyapunov/stderr"][:3] <= 3e-3)
        assert np.isneginf(h["lyapunov/exponents"][7])
        ex = h["lyapunov/exponents"][:]
    win = [a if a != "4000" else str(int(T)) for a in TARGET_WIN]
    g = cli_file(exe, tmp_path, "fx", "lyapunov", "--model", "nonsmooth", *win)
    diff = file_differences(f, g)
    # only the rule's attributes and t_total (4000 against the window) may differ
    rule = {"stopped_by", "t_averaged", "target_stderr", "target_exponents", "target_min_time",
            "t_total"}
    for d in diff:
        if d[0] == "attributes":
            assert set(d[2]) <= rule, d
        else:
            assert d[0] == "attribute" and d[2] in rule, d
    # the sweep: each point the single run
    s = cli_file(exe, tmp_path, "sw", "lyapunov-sweep", "--model", "nonsmooth", "--values",
                 "0.002", *TARGET_WIN[2:], *TARGET_RULE)
    with h5py.File(s, "r") as h:
        assert h["lyapunov_sweep/stopped_by_target"][0] == 1
        assert h["lyapunov_sweep/t_averaged"][0] == T
        assert h["lyapunov_sweep/exponents"][0].tobytes() == ex.tobytes()
    # Python: the program's result and file
    r = stickslip.lyapunov(stickslip.Model(v0=0.002), method="nonsmooth-dopri5",
                           attractor="off", t_transient=200.0, t_total=4000.0, dt_ortho=1.0,
                           target_stderr=3e-3, target_min_time=500.0, target_exponents=3)
    assert r.target_reached and r.t_end - r.t_start == T
    for name in ("exponents", "stderr", "block_means", "running", "y_end"):
        assert_same(getattr(r, name), f, f"lyapunov/{name}")
    assert_same_file(f, saved(r, tmp_path))


def test_orbit_evals_bounds_the_limits_search(run, tmp_path):
    """`lyapunov --model nonsmooth --orbit-evals N`: the smooth search's budget. At V0 =
    0.011 the limit's first candidate (tau ~8500) needs more than 3e7 evaluations of its
    maps (test_orbit_budget.c); with 2e5 the search gives up with the smooth model's
    message and the time average follows, in the same file layout.  Catches the option
    not reaching the limit's search (it would then spend the 3e7, ~6 s, and report
    t-transient + t-total)."""
    out = tmp_path / "b.h5"
    r = run("lyapunov", "--model", "nonsmooth", "--v0", "0.011", "--orbit-evals", "2e5",
            "--t-total", "2000", "-o", out)
    assert r.returncode == 0, r.stderr
    assert "the candidates' maps spent --orbit-evals" in r.stdout
    with h5py.File(out, "r") as f:
        assert f["lyapunov/exponents"].shape == (8,)
        assert f["lyapunov"].attrs["t_total"] == 2000


def test_lyapunov_replicas_of_the_limit(run, tmp_path):
    """`lyapunov --model nonsmooth --replicas 2`: each replica is bit for bit the single
    run from its initial state (X1 += 1e-4 (r + 1)), whatever the threads; the pooled
    lambda_8 is -inf exactly (error bar 0, not NaN, and classified negative).  Catches:
    replicas of the smooth model in a file that says nonsmooth, a -inf pooled into NaN."""
    win = ["--v0", "0.002", "--attractor", "off", "--t-transient", "100", "--t-total", "500"]
    out = tmp_path / "r.h5"
    r = run("lyapunov", "-q", "--model", "nonsmooth", *win, "--replicas", "2", "--threads", "2",
            "-o", out)
    assert r.returncode == 0, r.stderr
    one = tmp_path / "one.h5"
    r = run("lyapunov", "-q", "--model", "nonsmooth", *win, "--y0", "2e-4,0,0,0,0,0,0,0",
            "-o", one)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f, h5py.File(one, "r") as g:
        assert f.attrs["model_kind"] in (b"nonsmooth", "nonsmooth")
        rep = f["lyapunov/replicas/exponents"][:]
        assert rep[1].tobytes() == g["lyapunov/exponents"][:].tobytes()
        assert np.isneginf(f["lyapunov/exponents"][7]) and f["lyapunov/stderr"][7] == 0
        assert f["lyapunov"].attrs["n_negative"] >= 1


def test_limit_bistable_at_0015(run, tmp_path):
    """At V0 = 0.015 the paper's eps = 1e-4 reaches a 5-point orbit from the zero state
    and the limit a 10-point one; the 5-point orbit exists in the limit too: started on
    the eps = 1e-4 orbit, the limit stays on a 5-point orbit (measured: after 10150
    crossings, Hausdorff distance 2.2e-3 from the eps = 1e-4 orbit, of the order of the
    1e-2 between the two models' zero-state attractors and far from the 10-point one).
    Catches: a limit that loses the coexisting attractor (a transition rule that
    perturbs the motion at each switch), or a smooth model whose eps = 1e-4 orbit is
    the limit's (then the test of the distinct counts fails)."""
    out = tmp_path / "sm.h5"
    assert run("section", "-q", "--eps", "1e-4", "-o", out).returncode == 0
    with h5py.File(out, "r") as f:
        sm = f["section/y"][:]
    lim, _ = _section(run, tmp_path, "lim.h5", "--model", "nonsmooth")
    y0 = ",".join(f"{v:.17g}" for v in sm[-1])
    again, _ = _section(run, tmp_path, "again.h5", "--model", "nonsmooth", "--y0", y0,
                        "--skip", "2000")
    count = lambda y: len(np.unique(np.round(y[:, 0], 6)))   # points, to 1e-6
    assert count(sm) == 5 and count(lim) == 10 and count(again) == 5
    # on the 5-point orbit, not the 10-point one: measured 2.2e-3 from the
    # eps = 1e-4 orbit and 1.5e-2 from the zero state's limit orbit; 5e-3 splits
    # them with a factor > 2 either side
    assert _hausdorff(again, sm) < 5e-3 < _hausdorff(again, lim)


def test_lyapunov_sweep_of_the_limit(run, tmp_path):
    """`lyapunov-sweep --model nonsmooth`: each point is `lyapunov --model nonsmooth` at
    that V0 with the same window, bit for bit (the sweep runs the library's job per
    point: the search, else the time average), whatever the threads; the file says
    model_kind = nonsmooth.  V0 = 0.002 is chaotic (the time average: lambda_8 = -inf,
    a stick entry projects V2 away), V0 = 0.025 the limit's period-1 orbit (Newton).
    Catches: a point run on the smooth model (finite lambda_8 ~ -1/eps), a file
    without model_kind, a point that differs from the single run."""
    win = ["--t-transient", "2000", "--t-total", "3000"]
    files = {}
    for th in ("1", "2"):
        out = tmp_path / f"s{th}.h5"
        r = run("lyapunov-sweep", "-q", "--model", "nonsmooth", "--values", "0.002,0.025",
                "--threads", th, *win, "-o", out)
        assert r.returncode == 0, r.stderr
        files[th] = out
    with h5py.File(files["1"], "r") as a, h5py.File(files["2"], "r") as b:
        assert a.attrs["model_kind"] == b"nonsmooth"
        ex = a["lyapunov_sweep/exponents"][:]
        assert np.array_equal(ex, b["lyapunov_sweep/exponents"][:])
        att = a["lyapunov_sweep/attractor"][:]
    assert att[0] == 0 and att[1] != 0      # 0.002: the time average; 0.025: an orbit
    assert np.all(np.isneginf(ex[:, 7]))    # the limit's lambda_8 (the smooth: ~ -1/eps)
    for i, v0 in enumerate(("0.002", "0.025")):
        out = tmp_path / f"l{i}.h5"
        r = run("lyapunov", "-q", "--model", "nonsmooth", "--v0", v0, *win, "-o", out)
        assert r.returncode == 0, r.stderr
        with h5py.File(out, "r") as f:
            assert np.array_equal(f["lyapunov/exponents"][:], ex[i])


def test_fixed_point_of_the_limit(run, tmp_path):
    """`fixed-point --model nonsmooth`: the limit's steady sliding at V0 = 0.05 (mode
    slip+).  Known answer: there u = V0 = 500 eps and N >> eps, so the smooth model's
    tanh(u/eps) and tanh(N/eps)^3 are 1 in double precision and its d/dV2 of
    tanh(u/eps) (sech^2(500) / eps) underflows to 0: the smooth equilibrium at eps =
    1e-4 and its eigenvalues are the limit's up to the root finder's rounding
    (1e-12 on a state of size ~0.1, 1e-9 relative on eigenvalues that a 1e-12 change of
    the state moves by less).  And the limit's own search (`lyapunov --model
    nonsmooth`) gives the same rest point, exponents = these real parts (the same root
    finder, ss_nonsmooth_fixed_point, from the search's candidate instead of zero: 8e-16
    apart on 2026-12-21; 1e-10 relative allows for a root finder that stops at 1e3 ulp of
    the field).  Catches: the smooth field solved for the
    limit (no model_kind), a root outside its mode, the free mode's field."""
    paths = {}
    for name, args in (("ns", ["--model", "nonsmooth"]), ("sm", [])):
        out = tmp_path / f"{name}.h5"
        r = run("fixed-point", "--v0", "0.05", *args, "-o", out)
        assert r.returncode == 0, r.stderr
        paths[name] = out
    assert "slip+" in run("fixed-point", "--v0", "0.05", "--model", "nonsmooth").stdout
    with h5py.File(paths["ns"], "r") as a, h5py.File(paths["sm"], "r") as b:
        assert a.attrs["model_kind"] == b"nonsmooth" and "model_kind" not in b.attrs
        assert a["fixed_point"].attrs["mode"] == b"slip+"
        assert a["fixed_point"].attrs["normal_force"] > 0
        y, re = a["fixed_point/y"][:], a["fixed_point/eigenvalues_re"][:]
        assert np.allclose(y, b["fixed_point/y"][:], rtol=0, atol=1e-12)
        assert np.allclose(re, b["fixed_point/eigenvalues_re"][:], rtol=1e-9, atol=1e-13)
        assert np.allclose(a["fixed_point/eigenvalues_im"][:], b["fixed_point/eigenvalues_im"][:],
                           rtol=1e-9, atol=1e-13)
    # at rest on the belt (V2 = 0 to the root finder's rounding: the residual ~1e-17), stable
    assert abs(y[7]) < 1e-15 and np.all(re < 0)
    out = tmp_path / "l.h5"
    r = run("lyapunov", "-q", "--model", "nonsmooth", "--v0", "0.05", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        assert np.allclose(f["lyapunov/exponents"][:], re, rtol=1e-10, atol=1e-13)


@pytest.mark.parametrize("v0, args, kw, stable", [
    ("0.05", [], {}, True),
    # a guess and a tolerance; steady sliding at u = 3e-4 is unstable (the falling branch
    # of the friction law: -alpha u dominates there)
    ("0.0003", ["--y0", "0.01,0,0.001,0,0,0,0,0", "--tol", "1e-13"],
     dict(y0=[0.01, 0, 0.001, 0, 0, 0, 0, 0], tol=1e-13), False),
])
def test_python_fixed_point_of_the_limit(exe, tmp_path, v0, args, kw, stable):
    """stickslip.fixed_point(model_kind="nonsmooth") is `fixed-point --model nonsmooth`:
    the same root, eigenvalues, mode, residual and iterations bitwise (the same library call,
    ss_nonsmooth_fixed_point), save() writes the program's file (model_kind, mode), and
    load() of that file saves it again unchanged.  Catches the smooth root finder called for
    the limit (at 0.0003 the roots differ by 5e-4, test above), a mode lost on the way to
    the file, and a load() that reads the limit's file as the smooth model's."""
    import stickslip
    from api_compare import assert_same, assert_same_file, cli_file, saved

    r = stickslip.fixed_point(stickslip.Model(v0=float(v0)), model_kind="nonsmooth", **kw)
    f = cli_file(exe, tmp_path, "cli", "fixed-point", "--model", "nonsmooth", "--v0", v0, *args)
    assert r.mode == "slip+" and r.stable == stable
    for name, got in (("y", r.y), ("eigenvalues_re", r.eigenvalues.real),
                      ("eigenvalues_im", r.eigenvalues.imag)):
        assert_same(got, f, f"fixed_point/{name}")
    assert_same_file(f, saved(r, tmp_path))
    back = stickslip.load(f)
    assert back.mode == "slip+" and back.settings.get("model_kind") == "nonsmooth"
    assert_same_file(f, saved(back, tmp_path, "again"))
    smooth = stickslip.fixed_point(stickslip.Model(v0=float(v0)), **kw)
    assert smooth.mode is None and stickslip.load(saved(smooth, tmp_path, "sm")).mode is None


def test_python_fixed_point_of_the_limit_refused():
    """V0 = 0 (no rest point inside a slip mode) and an unknown model_kind: ValueError,
    naming the input, as the program's exit 2."""
    import stickslip

    with pytest.raises(ValueError, match="V0 = 0: expected V0 != 0"):
        stickslip.fixed_point(stickslip.Model(v0=0.0), model_kind="nonsmooth")
    with pytest.raises(ValueError, match="model_kind: expected 'smooth' or 'nonsmooth'"):
        stickslip.fixed_point(model_kind="sticky")


def test_fixed_point_of_the_limit_is_not_eps_1e4(run, tmp_path):
    """At V0 = 0.0003 = 3 eps the paper's smoothing still matters (tanh(3) = 0.995), so the
    limit's rest point differs from the smooth model's at eps = 1e-4 (by ~5e-4 in X1:
    over 1e-5, far above rounding); at eps = 1e-7 (u / eps = 3000: tanh = 1 and its
    derivative 0 in double precision) the smooth one is the limit's to the root
    finder's rounding (1e-12).  Catches the smooth field solved under --model nonsmooth."""
    ys = {}
    for name, args in (("ns", ["--model", "nonsmooth"]), ("e4", []), ("e7", ["--eps", "1e-7"])):
        out = tmp_path / f"{name}.h5"
        r = run("fixed-point", "-q", "--v0", "0.0003", *args, "-o", out)
        assert r.returncode == 0, r.stderr
        with h5py.File(out, "r") as f:
            ys[name] = f["fixed_point/y"][:]
    assert np.max(np.abs(ys["ns"] - ys["e4"])) > 1e-5
    assert np.allclose(ys["ns"], ys["e7"], rtol=0, atol=1e-12)
