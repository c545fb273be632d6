"""Golden file: a fixed-step RK4 run stored in data/golden/ (issue 2).

data/golden/rk4_v0_0.015_t100.h5 was written by
    stickslip trajectory --method rk4 --v0 0.015 --t-end 100 --dt-out 0.5
(the command is in its `command_line` attribute).  RK4 with a fixed step is
deterministic, so on the same platform and build the rerun is bitwise equal;
the golden predates ss_model_tanh (2 ulps from libm's tanh, src/model/model_impl.h),
which moves the rerun by 6.3e-15 (measured 2026-12-18), and was kept so.

Tolerance on the state, ATOL = 1e-12: a build with FMA contraction
(-march=native -ffp-contract=fast) differs from the golden by at most
3.5e-15 over tau in [0, 100] (measured when the golden was made); another
libm's tanh (1 ulp) perturbs at the same level.  1e-12 leaves a factor ~300
for such platform noise yet stays far below the change a real defect makes
(measured: a step of 0.0011 instead of 0.001 moves the state by 2.6e-9, the
fifth digit of e2 by 7.9e-6); the last test keeps that margin checked.
"""
import pathlib

import h5py
import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "data/golden/rk4_v0_0.015_t100.h5"
ATOL = 1e-12   # see the module docstring
PAPER = dict(a1=0.07836, a2=0.03344, a3=0.04058, b1=0.09375, b2=0.03314, c1=0.02689,
             c2=0.02666, c3=0.06181, c4=0.03264, fg=0.00529, e1=1.37931, e2=0.47237,
             mu0=0.8, alpha=15.59, beta=4252.12, eps=1e-4)


def rerun(run, tmp_path, *extra):
    with h5py.File(GOLDEN) as g:
        a = g.attrs
        args = ["trajectory", "--method", a["method"], "--v0", repr(float(a["v0"])),
                "--h", repr(float(a["h"])), "--t-end", repr(float(a["t_end"])),
                "--dt-out", repr(float(a["dt_out"])), "-q"]
    out = tmp_path / "rerun.h5"
    r = run(*args, *extra, "-o", out)
    assert r.returncode == 0, r.stderr
    return out


def max_diff(path):
    with h5py.File(GOLDEN) as g, h5py.File(path) as f:
        assert np.array_equal(g["trajectory/t"][:], f["trajectory/t"][:])
        return float(np.max(np.abs(g["trajectory/y"][:] - f["trajectory/y"][:])))


def test_golden_records_the_paper_parameters():
    with h5py.File(GOLDEN) as g:
        for k, v in PAPER.items():
            assert g.attrs[k] == v, k
        assert g.attrs["method"] == "rk4" and g.attrs["h"] == 0.001
        assert g["trajectory/y"].shape == (201, 8)


def test_rerun_matches_golden(run, tmp_path):
    d = max_diff(rerun(run, tmp_path))
    assert d <= ATOL, f"max |y - golden| = {d:.17g} > {ATOL}"


@pytest.mark.parametrize("extra", [("--h", "0.0011"), ("--set", "e2=0.47238")])
def test_golden_comparison_detects_a_real_change(run, tmp_path, extra):
    """The comparison has teeth: a 10% wrong step (the smallest change
    measured, 2.6e-9) or a parameter off in its fifth digit (7.9e-6) exceed
    ATOL at least a thousandfold."""
    d = max_diff(rerun(run, tmp_path, *extra))
    assert d > 1e3 * ATOL, f"a changed run differs by only {d:.3g}"
