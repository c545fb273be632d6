"""The Python API against the stickslip program: the same settings give
bitwise the same results, save() writes the program's file, load() reads
every file kind the program writes.

Each test runs one short case both ways (the engine in-process through
`import stickslip`, the program built from the same tree, $STICKSLIP_EXE)
and compares every number by its bytes (api_compare.py: tolerance 0, since
the two run the same object code of the library on the same input: the
engine links the very static layers libstickslip.so is made of).  Defects
caught: a default that differs between the package and its command (a
method, a tolerance, a section, a window, the attractor shortcut), a
setting passed to the wrong field, a sweep's values computed another way
(numpy's linspace rounds differently from ss_sweep_values), a record stored
under another index or with its NaN padding lost, a file layout of the
package's own (save) or a reader that drops or misreads a dataset (load).
"""
import h5py
import numpy as np
import pytest

import stickslip
from api_compare import assert_same, assert_same_file, cli_file, same_bits, saved

QUICK = dict(skip=20, keep=8)
QUICK_ARGS = ["--skip", "20", "--keep", "8"]
LYAP = dict(t_transient=200, t_total=400, dt_ortho=1)
LYAP_ARGS = ["--t-transient", "200", "--t-total", "400", "--dt-ortho", "1"]


# ---- trajectory -------------------------------------------------------------

@pytest.mark.parametrize("kw, args", [
    ({}, []),                                                     # the default method
    ({"paper_method": True, "t_out_start": 20.0}, ["--paper-method", "--t-out-start", "20"]),
    ({"method": "cvode", "model": stickslip.Model(v0=0.032, mu0=0.3),
      "y0": [0.1, 0, 0, 0, 0, 0, 0, 0]},
     ["--method", "cvode", "--v0", "0.032", "--set", "mu0=0.3", "--y0", "0.1,0,0,0,0,0,0,0"]),
])
def test_trajectory(exe, tmp_path, kw, args):
    model = kw.pop("model", None)
    r = stickslip.trajectory(model, t_end=40.0, **kw)
    f = cli_file(exe, tmp_path, "cli", "trajectory", "--t-end", "40", *args)
    for name in ("t", "y", "normal_force", "friction"):
        assert_same(getattr(r, name), f, f"trajectory/{name}")
    assert r["V1"] is not None and same_bits(r["V1"], r.y[:, 4]) and r.columns[4] == "V1"
    assert_same_file(f, saved(r, tmp_path))           # save(): the program's file
    back = stickslip.load(f)                           # load(): the same arrays, model, method
    assert same_bits(back.y, r.y) and back.model == r.model
    assert back.settings["method"] == r.settings["method"]


# ---- section ----------------------------------------------------------------

@pytest.mark.parametrize("kw, args", [
    ({}, []),
    ({"method": "rkck", "direction": "falling", "var": "X1"},
     ["--method", "rkck", "--direction", "falling", "--var", "X1"]),
    ({"paper_method": True, "model": stickslip.Model(v0=0.032)}, ["--paper-method", "--v0", "0.032"]),
])
def test_section(exe, tmp_path, kw, args):
    model = kw.pop("model", None)
    r = stickslip.section(model, **QUICK, **kw)
    f = cli_file(exe, tmp_path, "cli", "section", *QUICK_ARGS, *args)
    assert_same(r.t, f, "section/t")
    assert_same(r.y, f, "section/y")
    with h5py.File(f) as h:
        assert r.found == h["section"].attrs["found"] and r.status == "complete"
    assert_same_file(f, saved(r, tmp_path))
    back = stickslip.load(f)
    assert same_bits(back.t, r.t) and back.found == r.found and back.settings["var"] == r.settings["var"]


def test_section_short(exe, tmp_path):
    """max_time before skip + keep: status 'short' and a warning, as the
    program's status = short; the kept crossings still equal its."""
    with pytest.warns(RuntimeWarning, match="status = 'short'"):
        r = stickslip.section(method="cvode", max_time=100.0, **QUICK)
    f = cli_file(exe, tmp_path, "cli", "section", "--method", "cvode", "--max-time", "100",
                 *QUICK_ARGS)
    assert r.status == "short" and r.kept < 8
    assert_same_file(f, saved(r, tmp_path))


# ---- bifurcation ------------------------------------------------------------

@pytest.mark.parametrize("threads", [1, 2])
def test_bifurcation_threads(exe, tmp_path, threads):
    """The default sweep over V0 (4 values) on 1 and 2 threads: the
    program's values (ss_sweep_values), sections, NaN padding."""
    r = stickslip.bifurcation(n=4, threads=threads, **QUICK)
    f = cli_file(exe, tmp_path, "cli", "bifurcation", "--n", "4", "--threads", threads, *QUICK_ARGS)
    assert_same(r.values, f, "bifurcation/v0")
    for name in ("t", "y", "found", "kept", "status", "t_reached", "y_end"):
        assert_same(getattr(r, name), f, f"bifurcation/{name}")
    assert_same_file(f, saved(r, tmp_path))
    back = stickslip.load(f)
    assert same_bits(back.y, r.y) and back.param == "v0"
    assert_same_file(f, saved(back, tmp_path, "again"))   # a loaded result saves the same file


def test_bifurcation_other_parameter_downwards(exe, tmp_path):
    """Any parameter, downwards, as a chain (--start continue)."""
    r = stickslip.bifurcation(param="mu0", span=(0.9, 0.7), n=3, start="continue",
                              method="rkck", **QUICK)
    f = cli_file(exe, tmp_path, "cli", "bifurcation", "--param", "mu0", "--from", "0.9", "--to",
                 "0.7", "--n", "3", "--start", "continue", "--method", "rkck", *QUICK_ARGS)
    assert_same(r.values, f, "bifurcation/mu0")
    assert np.all(np.diff(r.values) < 0)
    assert_same_file(f, saved(r, tmp_path))


def test_bifurcation_values_list(exe, tmp_path):
    r = stickslip.bifurcation(values=[0.032, 0.002, 0.015], threads=2, **QUICK)
    f = cli_file(exe, tmp_path, "cli", "bifurcation", "--values", "0.032,0.002,0.015",
                 "--threads", "2", *QUICK_ARGS)
    assert_same_file(f, saved(r, tmp_path))


# ---- lyapunov, attractor, fixed point ---------------------------------------

@pytest.mark.parametrize("kw, args", [
    ({"attractor": "off"}, ["--attractor", "off"]),                        # the time average
    ({"paper_method": True, "dt_ortho": 1.0, "t_transient": 200, "t_total": 400},
     ["--paper-method"] + LYAP_ARGS),                                        # rk4, all 8 from QR
    ({"method": "rkck", "ortho": "householder", "exponents": 4, "tangent": "dense"},
     ["--method", "rkck", "--ortho", "householder", "--exponents", "4", "--tangent", "dense"]),
])
def test_lyapunov_time_average(exe, tmp_path, kw, args):
    kw = dict(LYAP, **kw)
    r = stickslip.lyapunov(stickslip.Model(v0=0.002), **kw)
    f = cli_file(exe, tmp_path, "cli", "lyapunov", "--v0", "0.002", *LYAP_ARGS, *args)
    assert r.source == "time average"
    for name in ("exponents", "stderr", "second_half", "zero_band", "block_means",
                 "block_edges", "running", "running_t", "y_end"):
        assert_same(getattr(r, name), f, f"lyapunov/{name}")
    assert_same_file(f, saved(r, tmp_path))
    back = stickslip.load(f)
    assert back.source == "time average" and same_bits(back.running, r.running)
    assert_same_file(f, saved(back, tmp_path, "again"))


TARGET = dict(attractor="off", t_transient=200, t_total=4000, dt_ortho=1,
              target_min_time=500, target_exponents=3)
TARGET_ARGS = ["--attractor", "off", "--t-transient", "200", "--t-total", "4000",
               "--dt-ortho", "1", "--target-min-time", "500", "--target-exponents", "3"]


def test_lyapunov_target_stderr(exe, tmp_path):
    """target_stderr= is `lyapunov --target-stderr`: at V0 = 0.002 the
    target 3e-3 on lambda_1..3 is reached after ~2500 of the 4000 (the
    program's own run, 2026-12-21), so the run stops there; the same run,
    the same file, and load() says it was the target that stopped it.  A
    target the window cannot reach (1e-4, se_1 ~2.5e-3 at 4000) leaves the
    run as it is without one, bit for bit."""
    m = stickslip.Model(v0=0.002)
    r = stickslip.lyapunov(m, target_stderr=3e-3, **TARGET)
    f = cli_file(exe, tmp_path, "cli", "lyapunov", "--v0", "0.002", "--target-stderr", "3e-3",
                 *TARGET_ARGS)
    assert r.target_reached and r.t_end - r.t_start < 4000
    assert np.all(r.stderr[:3] <= 3e-3) and r.t_end - r.t_start >= 500
    for name in ("exponents", "stderr", "block_means", "running", "y_end"):
        assert_same(getattr(r, name), f, f"lyapunov/{name}")
    assert_same_file(f, saved(r, tmp_path))
    back = stickslip.load(f)
    assert back.target_reached and back.settings["target_stderr"] == 3e-3
    assert_same_file(f, saved(back, tmp_path, "again"))
    # never reached: the whole window, the run without a target
    kw = {k: v for k, v in TARGET.items() if not k.startswith("target")}
    never = stickslip.lyapunov(m, target_stderr=1e-4, **TARGET)
    plain = stickslip.lyapunov(m, **kw)
    assert not never.target_reached and not plain.target_reached
    assert never.t_end - never.t_start == 4000
    assert same_bits(never.exponents, plain.exponents) and same_bits(never.stderr, plain.stderr)


@pytest.mark.parametrize("kw, msg", [
    ({"target_exponents": 3}, "target_exponents: it belongs to target_stderr"),
    ({"target_min_time": 10.0}, "target_min_time: it belongs to target_stderr"),
    ({"target_stderr": 0.0}, "target_stderr: expected a finite number > 0"),
    ({"target_stderr": float("inf")}, "target_stderr: expected a finite number > 0"),
    ({"target_stderr": 1e-3, "target_exponents": 0}, "target_exponents: expected a whole number >= 1"),
    ({"target_stderr": 1e-3, "target_exponents": 8},   # lambda_8 is the sum rule's
     "target_count = 8 must lie in [0, 7]"),
    ({"target_stderr": 1e-3, "target_min_time": -1.0}, "target_min_time = -1"),
])
def test_lyapunov_target_refused(kw, msg):
    with pytest.raises(ValueError, match=msg.replace("[", r"\[").replace("]", r"\]")):
        stickslip.lyapunov(stickslip.Model(v0=0.002), attractor="off", t_transient=10,
                           t_total=100, dt_ortho=1, **kw)


def test_lyapunov_default_finds_the_periodic_orbit(exe, tmp_path):
    """V0 = 0.015 with every default: the attractor shortcut finds the
    periodic orbit; exponents, error bars, Floquet multipliers, the orbit's
    point as the program's."""
    r = stickslip.lyapunov(stickslip.Model(v0=0.015))
    f = cli_file(exe, tmp_path, "cli", "lyapunov", "--v0", "0.015")
    assert r.source == "periodic orbit" and r.attractor.kind == "periodic"
    for name in ("exponents", "stderr", "zero_band", "orbit_point", "y_end"):
        assert_same(getattr(r.attractor, name), f, f"lyapunov/{name}")
    assert_same(r.attractor.multipliers.real, f, "lyapunov/multipliers_re")
    assert_same(r.attractor.multipliers.imag, f, "lyapunov/multipliers_im")
    assert_same_file(f, saved(r, tmp_path))
    # the shortcut alone: the same orbit, the same file
    a = stickslip.attractor(stickslip.Model(v0=0.015))
    assert a.kind == "periodic" and same_bits(a.exponents, r.exponents)
    assert_same_file(f, saved(a, tmp_path, "attractor"))
    back = stickslip.load(f)
    assert back.source == "periodic orbit" and same_bits(back.attractor.multipliers,
                                                         r.attractor.multipliers)


def test_fixed_point(exe, tmp_path):
    r = stickslip.fixed_point(stickslip.Model(v0=0.05))
    f = cli_file(exe, tmp_path, "cli", "fixed-point", "--v0", "0.05")
    assert_same(r.y, f, "fixed_point/y")
    assert_same(r.eigenvalues.real, f, "fixed_point/eigenvalues_re")
    assert_same(r.eigenvalues.imag, f, "fixed_point/eigenvalues_im")
    assert r.stable and r["V2"] == r.y[7]
    assert_same_file(f, saved(r, tmp_path))
    assert same_bits(stickslip.load(f).eigenvalues, r.eigenvalues)


SWEEP_LYAP = dict(t_transient=100, t_total=200, dt_ortho=2)
SWEEP_LYAP_ARGS = ["--t-transient", "100", "--t-total", "200", "--dt-ortho", "2"]


@pytest.mark.parametrize("kw, args", [
    ({"n": 3, "threads": 2}, ["--n", "3", "--threads", "2"]),            # a line, the defaults
    ({"span": (0.01, 0.05), "n": 2, "param2": "mu0", "span2": (0.9, 0.7), "n2": 2,
      "attractor": "off", "threads": 1},
     ["--from", "0.01", "--to", "0.05", "--n", "2", "--param2", "mu0", "--from2", "0.9",
      "--to2", "0.7", "--n2", "2", "--attractor", "off", "--threads", "1"]),   # a 2-D map
])
def test_lyapunov_sweep(exe, tmp_path, kw, args):
    """The sweep against `stickslip lyapunov-sweep`: every dataset of the
    file bitwise (the records decoded by the library's one decoder), save()
    the program's file, and a loaded file saved again the same file."""
    r = stickslip.lyapunov_sweep(**SWEEP_LYAP, **kw)
    f = cli_file(exe, tmp_path, "cli", "lyapunov-sweep", *SWEEP_LYAP_ARGS, *args)
    with h5py.File(f) as h:
        g = h["lyapunov_sweep"]
        assert same_bits(r.values[0], g["p1"][()])
        for name in g:
            if name not in ("p1", "p2") and "cpu" not in name:
                assert same_bits(r[name], g[name][()]), name
    assert_same_file(f, saved(r, tmp_path))
    back = stickslip.load(f)
    assert isinstance(back, stickslip.LyapunovSweep) and back.params == r.params
    assert_same_file(f, saved(back, tmp_path, "again"))


def test_load_refuses_other_files(tmp_path):
    p = tmp_path / "other.h5"
    with h5py.File(p, "w") as f:
        f["x"] = [1.0]
    with pytest.raises(ValueError, match="not a stickslip file"):
        stickslip.load(p)


def test_load_table1(tmp_path):
    """reproduce's table1.h5 (written by the Table 1 scene, minutes of work:
    here a file of its layout, as test_lyapunov.py's table1 tests make one):
    every dataset of /table1 and its attributes."""
    p = tmp_path / "table1.h5"
    with h5py.File(p, "w") as f:
        f.attrs["kind"] = np.bytes_("table1")
        g = f.create_group("table1")
        g["v0"] = np.array([0.002, 0.015])
        g["exponents"] = np.arange(16.0).reshape(2, 8)
        g.attrs["scale"] = np.bytes_("quick")
    r = stickslip.load(p)
    assert isinstance(r, stickslip.Table1) and r.attrs["kind"] == "table1"
    assert same_bits(r["exponents"], np.arange(16.0).reshape(2, 8)) and r.settings["scale"] == "quick"
