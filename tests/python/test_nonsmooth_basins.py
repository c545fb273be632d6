"""`stickslip basins --model nonsmooth`: the basins of the limit's coexisting
attractors (issue 18; docs/nonsmooth.md).

At V0 = 0.015 the limit has two attractors, a cycle of 10 crossings of V1 = 0
rising (the one the zero state reaches, T = 203.8685334) and one of 5 (the one
the paper's eps = 1e-4 attractor continues to, T = 101.9330987): the periods
of Newton's orbits in tests/steppers/test_nonsmooth_multistable.c.  A 4 x 4
slice of X1 x X2 in [-0.05, 0.05] around the zero state holds starts of both
(7 on the first and 9 on the second measured).  Checked:
- both attractors appear, with those crossings per period and periods within
  1e-5 relative: a start has settled once its returns are within tol = 1e-6
  (relative), so its point is within tol / (1 - |mu_2|) = 1e-6 / 0.14 ~ 7e-6
  of the orbit (B's |mu_2| = 0.86, the slower), and the return time moves
  with the point at a relative sensitivity of order one (measured 2.8e-9);
- 1 and 2 threads give the same file (every dataset but CPU times);
- the file says it is of the limit (model_kind, method);
- at V0 = 0.025 a 3 x 3 slice through the eps = 1e-4 attractor's orbit point (B,
  11 crossings, T = 243.4268467) holds starts of it and of the zero state's A (1
  crossing, T = 6.6838260), reported at its own period, 1 crossing: A's slowest
  multipliers, |mu| = 0.993 at 2.06 rad ~ 2 pi / 3, make the returns after 3
  crossings the first within tol, and basins' period check reduces k = 3 to the
  divisor 1 once its returns close (docs/nonsmooth.md; before that check the
  attractor was listed as a cycle of 3 crossings); its period T within tol / (1
  - 0.993) = 1.4e-4 relative;
- stickslip.basins(method="nonsmooth-dopri5") in-process: the command's labels,
  settle times and periods, bitwise.
"""
import h5py
import numpy as np

ARGS = ["--model", "nonsmooth", "--v0", "0.015", "--nx", "4", "--ny", "4", "-q"]
ORBITS = {10: 203.8685334481, 5: 101.9330986825}   # k: T (test_nonsmooth_multistable)


def _attr(f, name):
    v = f.attrs[name]
    return v.decode() if isinstance(v, bytes) else v


def test_both_attractors_and_threads(run, tmp_path):
    files = []
    for n in (1, 2):
        out = tmp_path / f"t{n}.h5"
        r = run("basins", *ARGS, "--threads", n, "-o", out)
        assert r.returncode == 0, r.stderr
        files.append(out)
    with h5py.File(files[0]) as a, h5py.File(files[1]) as b:
        assert _attr(a, "model_kind") == "nonsmooth"
        assert _attr(a, "method") == "nonsmooth-dopri5"
        names = []
        a.visit(names.append)
        for name in names:
            if isinstance(a[name], h5py.Dataset) and "cpu" not in name:
                assert np.array_equal(a[name][()], b[name][()], equal_nan=True), name
        bas = a["basins"]
        assert bas.attrs["n_attractors"] == 2
        at = bas["attractors"]
        ks = sorted(int(k) for k in at["crossings_per_period"][:])
        assert ks == [5, 10], ks
        for k, T in zip(at["crossings_per_period"][:], at["period"][:]):
            assert abs(T - ORBITS[int(k)]) <= 1e-5 * ORBITS[int(k)], (k, T)
        labels = bas["label"][:]
        assert set(np.unique(labels)) == {0, 1}, labels


# B's point on the section at V0 = 0.025 (test_nonsmooth_multistable's Newton orbit)
B025 = ("0.00560018488062,-0.182277080612,-0.118503854362,0.0513030294865,0,"
        "-0.0036755765341,0.00745795630997,0.024082771414")


def test_both_attractors_at_0025(run, tmp_path):
    out = tmp_path / "b.h5"
    r = run("basins", "--model", "nonsmooth", "--v0", "0.025", "--y0", B025, "--x-range",
            "-0.1,0.1", "--y-range", "-0.05,0.25", "--nx", "3", "--ny", "3", "-q", "--threads",
            "2", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        at = f["basins/attractors"]
        got = sorted(zip(at["crossings_per_period"][:], at["period"][:]))
    assert [int(k) for k, _ in got] == [1, 11], got
    assert abs(got[0][1] - 6.6838260397) <= 1.4e-4 * got[0][1], got
    assert abs(got[1][1] - 243.4268467470) <= 1e-5 * got[1][1], got


def test_python_basins_nonsmooth_is_the_command(run, tmp_path):
    import pytest
    stickslip = pytest.importorskip("stickslip")
    out = tmp_path / "cli.h5"
    r = run("basins", "--model", "nonsmooth", "--v0", "0.015", "--nx", "2", "--ny", "2",
            "-q", "--threads", "1", "-o", out)
    assert r.returncode == 0, r.stderr
    b = stickslip.basins(stickslip.Model(v0=0.015), nx=2, ny=2, threads=2,
                         method="nonsmooth-dopri5")
    with h5py.File(out) as f:
        for name in ("label", "t_settle", "period", "crossings", "y_end"):
            assert np.array_equal(f["basins"][name][()], b[name], equal_nan=True), name


def test_refuses_eps(run, tmp_path):
    out = tmp_path / "x.h5"
    r = run("basins", *ARGS, "--eps", "1e-3", "-o", out)
    assert r.returncode == 2
    assert "--eps" in r.stderr
    assert not out.exists()
