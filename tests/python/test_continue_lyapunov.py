"""Stability along a continued branch against the Lyapunov spectrum
(issue 17: "stability along the branch agrees with the sign of the largest
nontrivial Lyapunov exponent at sampled points").

The branches are the ones bench/continuation.py wrote to data/continuation
(`stickslip continue --branch orbit ...`, each file carries its command).
At a sampled point the time average `stickslip.lyapunov` is started on the
branch's own point on the section (attractor search off, no transient) and
run for N periods of the orbit.  Its exponents are then those of the orbit
itself, the Floquet exponents ln|mu_i| / T: one is the trivial 0 of the
flow direction, and the largest nontrivial one must be ln|mu_1| / T of the
branch's leading multiplier, negative where the branch says stable and
positive where it says unstable.

Why the trajectory stays on an unstable orbit long enough: the point is
the corrector's, within newton_tol = 1e-8 of the orbit; an error grows by
|mu_1| a period, so after N = 100 periods at |mu_1| <= 1.083 it is below
1e-8 * 1.083^100 = 3e-5, still in the orbit's linear neighbourhood.

Tolerances: the largest nontrivial exponent within 3 batch-means standard
errors (plus the trivial exponent's own deviation from 0, the 1/T error of
any time average started off the asymptotic frame: it is measured, not
assumed) of ln|mu_1| / T, and its sign significant at 2 standard errors.
At these points |ln|mu_1|| / T is 1.9, 2.5, 2.6 and 13.6 standard errors
of a run of this length, so a multiplier of the wrong side (ln|mu_1| of the
other sign) misses the first check by >= 3.7 standard errors: the check is
not vacuous.  The trivial exponent is the
one of the three largest nearest 0 (the nontrivial ones are >= 2e-4 from
it at these points).

Defects caught: multipliers of the wrong map (P instead of P^k, or DP
without the section projection), a stability count off by the trivial
multiplier, a branch point's state not on the orbit (the time average
then measures another attractor), unstable and stable swapped.
"""
import pathlib

import numpy as np
import pytest

import stickslip

DATA = pathlib.Path(__file__).resolve().parents[2] / "data" / "continuation"

# (branch file, point index, periods): two stable points (the period-1
# orbit near 0.02 and the 8-crossing one above its doubling) and two
# unstable ones (the 8-crossing orbit past its period doubling at
# 0.0319800674, the 11-crossing window past its fold at 0.0253117)
CASES = [("orbit_0.02_down", 14, 2700, True),
         ("orbit_0.032_up", 5, 100, True),
         ("orbit_0.032_down", 5, 100, False),
         ("orbit_0.025_up", 11, 100, False)]


@pytest.mark.parametrize("name, i, periods, stable", CASES)
def test_largest_nontrivial_exponent_is_the_branchs(name, i, periods, stable):
    c = stickslip.load(DATA / f"{name}.h5")
    assert bool(c.n_unstable[i] == 0) == stable, "the sample's premise"
    T = c.period[i]
    floquet = np.log(np.abs(c.eigenvalues[i, 0])) / T
    t_total = 10.0 * round(periods * T / 10.0)     # a whole number of dt_ortho = 10
    r = stickslip.lyapunov(stickslip.Model(v0=c.values[i]), y0=c.x[i], attractor="off",
                           t_transient=0.0, t_total=t_total, dt_ortho=10.0,
                           rtol=1e-10, atol=1e-12)
    top = r.exponents[:3]
    j = int(np.argmin(np.abs(top)))                 # the trivial exponent
    k = 0 if j != 0 else 1                          # the largest of the others
    lam, se = r.exponents[k], r.stderr[k]
    trivial = abs(top[j])
    assert abs(lam - floquet) <= 3 * se + trivial, (name, i, lam, se, floquet, trivial)
    assert (lam < -2 * se) if stable else (lam > 2 * se), (name, i, lam, se, stable)
