#!/usr/bin/env python3
"""The work-precision and stability study of stickslip (issue 5), one command.

    .venv/bin/python bench/work_precision.py [--quick | --tiny] [--out DIR]
                                             [--bench build/bench/bench_work_precision]

Runs, in this order, and writes to DIR (default data/work_precision):
  model_check.csv      the numpy model below against the C model (src/model/model.c) on
                       states of the reference trajectories and around them; the
                       run stops if they differ (tolerance in check_model());
  trajectory_v0_0.015.csv, trajectory_v0_0.002.csv
                       error over tau in [0, 200] (V0 = 0.015, from zero) and over
                       [0, 50] (V0 = 0.002, chaotic, from a point of its attractor:
                       50 is about one Lyapunov time 1/lambda_1 = 1/0.015), against
                       CPU time and right-hand-side evaluations, for every C method
                       (bench_work_precision trajectory) and scipy's solve_ivp
                       (LSODA, DOP853, Radau with the analytic Jacobian, RK45);
  section.csv          the invariant of the periodic motion (V0 = 0.015): the
                       Poincare section after 1000 crossings, Hausdorff error;
  lyapunov.csv         the largest exponent at V0 = 0.002 with its standard error;
  stability.csv        eps from 1e-3 to 1e-7 against step or tolerance, verdicts and
                       the stiffest eigenvalue beside each run;
  *.png                the charts; summary.md the tables and the conclusions that
                       follow from these numbers; meta.json the command, date, scale.

Timing: CPU time (time.process_time here, CLOCK_PROCESS_CPUTIME_ID in C), medians
over repeats with min and max; every ratio is against RK4 at h = 1e-3 (the paper's
method) measured in the same run: the C modes measure it themselves, and for scipy
this script runs the C baseline (bench_work_precision baseline) before and after
its scipy block, so that both are timed side by side on the same machine state.

Scales: full (default, ~5 min on this machine: 281 s), --quick (~3 min: fewer settings,
shorter Lyapunov runs), --tiny (seconds: the test harness's correctness check).
"""

from __future__ import annotations

import argparse
import csv
import datetime
import io
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
# The paper's parameters (Section 4), as src/model/model.c.
P = dict(a1=0.07836, a2=0.03344, a3=0.04058, b1=0.09375, b2=0.03314, c1=0.02689,
         c2=0.02666, c3=0.06181, c4=0.03264, fg=0.00529, e1=1.37931, e2=0.47237,
         mu0=0.8, alpha=15.59, beta=4252.12)
ATOL_REL = 1e-3          # atol = ATOL_REL rtol, as the C half (bench_work_precision.c)
MODEL_RTOL = 1e-13       # see check_model()
# The chaotic scene's start (V0 = 0.002): the state at tau = 5000 from zero
# (rk8pd rtol 1e-10, libm's tanh), the first row of the committed
# data/work_precision/trajectory_v0_0.002_reference.csv.  Given as numbers,
# not as "the state at 5000": on the chaotic attractor that state depends on
# every rounding before it, and with the library's tanh (2 ulps from libm's)
# it fell in a stretch without sticking, where RK4 at h = 1e-3 is exact to
# rounding and the scene charts nothing.
Y0_CHAOTIC = (0.042122465157485502, -0.056807626935432502, 0.0064631992613654928,
              0.095390381576255456, 0.0096538478755947062, 0.0044782638406869156,
              -0.00038753073700878823, 0.001917722894309854)
HOLDS, WRONG = 1e-3, 1e-1   # stability verdict thresholds, as the C half


# --- the model in numpy/Python: eq. (7) with eqs. (8)-(9) ----------------------

def make_model(v0: float, eps: float):
    """rhs(t, y) and jac(t, y) of eq. (7), written afresh from the paper (not
    translated from src/model/model.c line by line), in plain floats: an 8-vector is
    faster as Python floats than as numpy operations."""
    a1, a2, a3 = P["a1"], P["a2"], P["a3"]
    b1, b2 = P["b1"], P["b2"]
    c1, c2, c3, c4 = P["c1"], P["c2"], P["c3"], P["c4"]
    fg, e1, e2 = P["fg"], P["e1"], P["e2"]
    mu0, alpha, beta = P["mu0"], P["alpha"], P["beta"]
    tanh = math.tanh

    def ctanh(x):
        """The C library's tanh (src/model/model_impl.h), within 2 ulps of libm's:
        the Jacobian's 1 - tanh^2 cancels those ulps into mu0/eps times
        them, which check_model would see; the rhs keeps libm's (faster in
        Python, and there 2 ulps move f by < 1e-16, see check_model)."""
        a = abs(x)
        if a < 0.55:
            return tanh(x)
        if a >= 20.0:
            return math.copysign(1.0, x)
        e = math.exp(-2.0 * a)
        return math.copysign((1.0 - e) / (1.0 + e), x)

    def rhs(t, y):
        X1, Y1, phi, X2, V1, Z1, om, V2 = y
        N = fg - (e1 * Y1 - e2 * phi)                      # normal force
        fr = 0.0
        if N > 0:                                          # eq. (9): contact
            u = v0 - V2
            fk = mu0 * tanh(u / eps) - alpha * u + beta * u ** 3   # eq. (8)
            fr = fk * N * tanh(N / eps) ** 3
        return [V1, Z1, om, V2,
                -a1 * X1 - a2 * phi + a3 * X2,
                -b1 * Y1 + b2 * phi - fg,
                -c1 * X1 + c2 * Y1 - c3 * phi + c4 * X2,
                X1 + phi - X2 + fr]

    def jac(t, y):
        J = np.zeros((8, 8))
        J[0, 4] = J[1, 5] = J[2, 6] = J[3, 7] = 1.0
        J[4, 0], J[4, 2], J[4, 3] = -a1, -a2, a3
        J[5, 1], J[5, 2] = -b1, b2
        J[6, 0], J[6, 1], J[6, 2], J[6, 3] = -c1, c2, -c3, c4
        J[7, 0], J[7, 2], J[7, 3] = 1.0, 1.0, -1.0
        Y1, phi, V2 = y[1], y[2], y[7]
        N = fg - (e1 * Y1 - e2 * phi)
        if N > 0:
            u = v0 - V2
            tu, tn = ctanh(u / eps), ctanh(N / eps)
            fk = mu0 * tu - alpha * u + beta * u ** 3
            dfk = mu0 / eps * (1 - tu * tu) - alpha + 3 * beta * u * u   # d fk / du
            G = N * tn ** 3
            dG = tn ** 3 + 3 * N / eps * tn ** 2 * (1 - tn * tn)          # d (N fn) / dN
            J[7, 1] = -e1 * dG * fk
            J[7, 2] += e2 * dG * fk
            J[7, 7] = -G * dfk                             # u = V0 - V2
        return J

    return rhs, jac


# --- running the C half ---------------------------------------------------------

def run_c(bench: str, args: list, what: str) -> list:
    t0 = time.time()
    p = subprocess.run([bench, *args], capture_output=True, text=True)
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        raise SystemExit(f"work_precision: {what}: bench_work_precision exited "
                         f"{p.returncode}")
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    print(f"  {what}: {len(rows)} rows, {time.time() - t0:.0f} s wall", file=sys.stderr)
    return rows


def fnum(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def write_csv(path: Path, rows: list) -> None:
    if not rows:
        return
    keys = list(rows[0].keys())
    for r in rows[1:]:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def c_baseline(bench: str, reps: int) -> dict:
    p = subprocess.run([bench, "baseline", "--reps", str(reps)], capture_output=True,
                       text=True, check=True)
    return {k: float(v) for k, v in next(csv.DictReader(io.StringIO(p.stdout))).items()}


# --- the model check --------------------------------------------------------------

def check_model(bench: str, states: list, out: Path) -> dict:
    """numpy rhs and Jacobian against the C model on `states` (eps, v0, y).

    Tolerance: |f_py - f_c| <= MODEL_RTOL * (1 + |f_c|) per component, the
    same for J.  Both evaluate the same formula in double precision, the
    Jacobians with the same tanh; the rhs here takes libm's, which the C
    library's is within 2 ulps of (src/model/model_impl.h), moving f_8 by at most
    2 macheps mu0 N, < 1e-16.  The order of the operations differs in places (u ** 3
    against u * u * u), which moves a result by a few roundings of its
    largest term (terms are O(1): fk is at most mu0 + ~1 here), i.e. ~1e-15.
    1e-13 leaves a factor 100 for that and still catches any wrong
    coefficient, sign or branch, which shows at 1e-4 relative or more."""
    text = "".join(f"{e:.17g} {v:.17g} " + " ".join(f"{x:.17g}" for x in y) + "\n"
                   for e, v, y in states)
    p = subprocess.run([bench, "model"], input=text, capture_output=True, text=True,
                       check=True)
    rows, worst = [], 0.0
    for (eps, v0, y), line in zip(states, p.stdout.splitlines()):
        vals = np.array([float(x) for x in line.split()])
        fc, Jc = vals[:8], vals[8:].reshape(8, 8)
        rhs, jac = make_model(v0, eps)
        fp, Jp = np.array(rhs(0.0, y)), jac(0.0, y)
        df = float(np.max(np.abs(fp - fc) / (1 + np.abs(fc))))
        dJ = float(np.max(np.abs(Jp - Jc) / (1 + np.abs(Jc))))
        N = P["fg"] - (P["e1"] * y[1] - P["e2"] * y[2])
        worst = max(worst, df, dJ)
        rows.append(dict(eps=eps, v0=v0, N=N, u=v0 - y[7], rhs_rel_diff=df, jac_rel_diff=dJ,
                         ok=df <= MODEL_RTOL and dJ <= MODEL_RTOL))
    write_csv(out / "model_check.csv", rows)
    n_contact = int(sum(r["N"] > 0 for r in rows))
    n_stick = int(sum(r["N"] > 0 and abs(r["u"]) < r["eps"] for r in rows))
    res = dict(states=len(rows), contact=n_contact, sticking=n_stick, worst=float(worst),
               tol=MODEL_RTOL, ok=bool(all(r["ok"] for r in rows)))
    print(f"  model check: {len(rows)} states ({n_contact} in contact, {n_stick} sticking), "
          f"worst relative difference {worst:.2e} (tolerance {MODEL_RTOL:g})", file=sys.stderr)
    if not res["ok"]:
        raise SystemExit("work_precision: the numpy model differs from the C model "
                         "(model_check.csv)")
    return res


def check_states(refs: dict, seed: int = 5) -> list:
    """States for the model check: points of the reference trajectories (all
    phases: flight, slip, stick) and random perturbations of them, which
    cross N = 0 and |u| < eps; eps 1e-4 (the paper's) and 1e-6."""
    rng = np.random.default_rng(seed)
    out = []
    for v0, grid in refs.items():
        ys = grid[:, 1:]
        idx = rng.choice(len(ys), size=min(24, len(ys)), replace=False)
        for i in idx:
            y = ys[i].copy()
            for eps in (1e-4, 1e-6):
                out.append((eps, v0, list(y)))
                z = y * (1 + 0.05 * rng.standard_normal(8))
                z[7] = v0 + eps * rng.standard_normal()      # inside the sticking band
                out.append((eps, v0, list(z)))
    return out


# --- scipy --------------------------------------------------------------------------

def scipy_runs(scene: str, v0: float, ref: np.ndarray, methods: list, reps: int,
               budget_s: float) -> list:
    """solve_ivp on the reference's grid; error = max over the grid of the
    max-norm difference (the C half's definition)."""
    from scipy.integrate import solve_ivp
    rhs, jac = make_model(v0, 1e-4)
    t = ref[:, 0]
    y0 = ref[0, 1:]
    scale = float(np.max(np.abs(ref[:, 1:])))
    rows = []
    for name, tols in methods:
        for rtol in tols:
            kw = dict(jac=jac) if name in ("Radau", "LSODA", "BDF") else {}
            times, sol = [], None
            for _ in range(reps):
                c0 = time.process_time()
                sol = solve_ivp(rhs, (t[0], t[-1]), y0, method=name, t_eval=t, rtol=rtol,
                                atol=ATOL_REL * rtol, first_step=1e-3
                                if name != "LSODA" else None, **kw)
                times.append(time.process_time() - c0)
                if not sol.success or times[-1] > budget_s:
                    break
            ok = sol.success and sol.y.shape[1] == len(t)
            err = float(np.max(np.abs(sol.y.T - ref[:, 1:]))) if ok else math.nan
            rows.append(dict(mode="trajectory", scene=scene, v0=v0, eps=1e-4,
                             method=f"scipy-{name}", param_name="rtol", param=rtol,
                             status=0 if ok else -3, status_name="SS_SUCCESS" if ok
                             else "SS_ESOLVER", reps=len(times),
                             cpu_median=statistics.median(times), cpu_min=min(times),
                             cpu_max=max(times), rhs_evals=sol.nfev,
                             jac_evals=getattr(sol, "njev", 0), steps="",
                             error=err, rel_error=err / scale, note="" if ok else sol.message))
            print(f"    scipy {name} rtol {rtol:g}: error {err:.2e}, "
                  f"{statistics.median(times):.2f} s, {sol.nfev} rhs", file=sys.stderr)
            if statistics.median(times) > budget_s:
                print(f"    scipy {name}: over {budget_s:g} s, tighter tolerances skipped",
                      file=sys.stderr)
                break
    return rows


def read_ref(path: Path) -> np.ndarray:
    return np.loadtxt(path, delimiter=",", skiprows=1)


# --- charts ---------------------------------------------------------------------------

FAMILY_STYLE = {
    "rk4": ("k", "o"), "cvode": ("tab:blue", "s"), "cvode-fd": ("tab:cyan", "s"),
    "rkck": ("tab:orange", "^"), "rk8pd": ("tab:red", "v"), "rkf45": ("tab:brown", "<"),
    "arkode-erk": ("tab:purple", "D"), "arkode-esdirk": ("tab:pink", "P"),
    "msbdf": ("tab:olive", "X"), "scipy-LSODA": ("tab:green", "h"),
    "scipy-DOP853": ("tab:gray", "*"), "scipy-Radau": ("darkgreen", "p"),
    "scipy-RK45": ("gold", "d"), "dopri5": ("tab:gray", "o"), "rodas4": ("magenta", "s"),
    "expo4": ("teal", "P"), "expo5": ("darkcyan", "p"), "dopri5-exp": ("navy", "X"),
}


def _fig(ncols: int, w: float = 6.2, h: float = 4.8):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(w * ncols, h))
    FigureCanvasAgg(fig)
    return fig, [fig.add_subplot(1, ncols, i + 1) for i in range(ncols)]


def _save(fig, path: Path) -> None:
    fig.tight_layout()
    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)


def _methods(rows):
    seen = []
    for r in rows:
        if r["method"] not in seen:
            seen.append(r["method"])
    return seen


def plot_wp(rows: list, title: str, path: Path, floor: float, xkey_cpu="cpu_ratio_rk4",
            ylabel="max error over the grid") -> None:
    fig, (a1, a2) = _fig(2)
    pts = [r for r in rows if r.get("verdict", "") not in ("reference", "reference_check")]
    for m in _methods(pts):
        rs = sorted([r for r in pts if r["method"] == m and fnum(r["error"]) > 0],
                    key=lambda r: fnum(r["cpu_median"]))
        if not rs:
            continue
        col, mk = FAMILY_STYLE.get(m, ("k", "."))
        x = np.array([fnum(r[xkey_cpu]) for r in rs])
        lo = np.array([fnum(r["cpu_min"]) / fnum(r["cpu_median"]) for r in rs]) * x
        hi = np.array([fnum(r["cpu_max"]) / fnum(r["cpu_median"]) for r in rs]) * x
        e = np.array([fnum(r["error"]) for r in rs])
        a1.errorbar(x, e, xerr=[x - lo, hi - x], color=col, marker=mk, ms=5, lw=1,
                    capsize=2, label=m)
        a2.plot([fnum(r["rhs_evals"]) for r in rs], e, color=col, marker=mk, ms=5, lw=1,
                label=m)
    base = [r for r in pts if r["method"] == "rk4" and fnum(r["param"]) == 1e-3]
    for ax in (a1, a2):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.25)
        if floor > 0:
            ax.axhline(floor, color="0.5", ls=":", lw=1)
            ax.text(ax.get_xlim()[0], floor, " reference check", va="bottom", fontsize=7,
                    color="0.4")
        ax.set_ylabel(ylabel)
    if base:
        b = base[0]
        a1.plot([1.0], [fnum(b["error"])], "o", ms=12, mfc="none", mec="k")
        a2.plot([fnum(b["rhs_evals"])], [fnum(b["error"])], "o", ms=12, mfc="none", mec="k")
    a1.set_xlabel("CPU time / CPU of RK4 h = 1e-3 (same run); bars: min..max")
    a2.set_xlabel("right-hand-side evaluations (Jacobian evaluations not counted)")
    a1.set_title(title, fontsize=9)
    a2.set_title("the same against evaluations of f", fontsize=9)
    a2.legend(fontsize=7, ncol=2, loc="best")
    _save(fig, path)


def plot_lyap(rows: list, path: Path) -> None:
    fig, (ax,) = _fig(1, 7.5, 4.8)
    ref = next(r for r in rows if r["verdict"] == "reference")
    l, s = fnum(ref["lambda1"]), fnum(ref["lambda1_se"])
    ax.axhspan(l - 3 * s, l + 3 * s, color="0.85", label="reference +- 3 se")
    ax.axhline(l, color="0.4", lw=1)
    pts = [r for r in rows if r["verdict"] not in ("reference", "reference_check")]
    for r in pts:
        col, mk = FAMILY_STYLE.get(r["method"], ("k", "."))
        ax.errorbar(fnum(r["cpu_ratio_rk4"]), fnum(r["lambda1"]), yerr=fnum(r["lambda1_se"]),
                    color=col, marker=mk, capsize=2, ls="none")
        ax.annotate(f"{r['method']} {r['param_name']}={fnum(r['param']):g}",
                    (fnum(r["cpu_ratio_rk4"]), fnum(r["lambda1"])), fontsize=6,
                    xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("CPU time / CPU of RK4 h = 1e-3 (same run)")
    ax.set_ylabel("lambda_1 (natural log per unit tau) +- 1 se")
    ax.set_title(f"largest Lyapunov exponent, V0 = {ref['v0']}, one tangent vector", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.25)
    _save(fig, path)


VERDICT_COLOR = {"holds": "#7fc97f", "inaccurate": "#fdc086", "WRONG": "#e7298a",
                 "detected": "#80b1d3"}
SHORT_STATUS = {"SS_ENONFINITE": "NaN", "SS_EMAXSTEPS": "max steps", "SS_ESOLVER": "solver",
                "SS_ERHS": "rhs"}


def plot_stability(rows: list, path: Path) -> None:
    from matplotlib.patches import Patch, Rectangle
    runs = [r for r in rows if r["verdict"] not in ("reference", "reference_check")]
    eps = sorted({fnum(r["eps"]) for r in runs}, reverse=True)
    keys = []
    for r in runs:
        k = (r["method"], fnum(r["param"]), r["param_name"])
        if k not in keys:
            keys.append(k)
    fig, (ax,) = _fig(1, 1.9 * len(eps) + 3.5, 0.33 * len(keys) + 1.6)
    lam = {fnum(r["eps"]): fnum(r["lambda_min"]) for r in rows if r["verdict"] == "reference"}
    for i, k in enumerate(keys):
        for j, e in enumerate(eps):
            r = next((r for r in runs if (r["method"], fnum(r["param"]), r["param_name"]) == k
                      and fnum(r["eps"]) == e), None)
            if r is None:
                continue
            ax.add_patch(Rectangle((j, i), 1, 1, color=VERDICT_COLOR[r["verdict"]], ec="w"))
            if r["verdict"] == "detected":
                txt = SHORT_STATUS.get(r["status_name"], r["status_name"])
            else:
                txt = f"{fnum(r['rel_error']):.0e}"
            if k[0] == "rk4":
                txt += f"\nh|l|={fnum(r['h_lambda']):.2g}"
            ax.text(j + 0.5, i + 0.5, txt, ha="center", va="center", fontsize=6)
    ax.set_xlim(0, len(eps))
    ax.set_ylim(len(keys), 0)
    ax.set_xticks([j + 0.5 for j in range(len(eps))])
    ax.set_xticklabels([f"eps={e:g}\nlambda_min={lam.get(e, math.nan):.3g}" for e in eps],
                       fontsize=7)
    ax.set_yticks([i + 0.5 for i in range(len(keys))])
    ax.set_yticklabels([f"{m} {pn}={p:g}" for m, p, pn in keys], fontsize=7)
    ax.set_title("V0 = 0.015, tau in [0, 200]: relative error against the reference at each eps"
                 " (cell text), or the failure our code reported", fontsize=8)
    ax.legend(handles=[Patch(color=c, label=v) for v, c in VERDICT_COLOR.items()],
              fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    _save(fig, path)


# --- summary ----------------------------------------------------------------------------

def cheapest_at(rows: list, target: float) -> list:
    """Per method: the cheapest setting whose error is <= target."""
    out = []
    for m in _methods(rows):
        ok = [r for r in rows if r["method"] == m and fnum(r["error"]) <= target
              and r.get("verdict", "") not in ("reference", "reference_check")]
        if ok:
            out.append(min(ok, key=lambda r: fnum(r["cpu_median"])))
    return sorted(out, key=lambda r: fnum(r.get("cpu_ratio_rk4")))


def md_table(header: list, rows: list) -> list:
    return ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"] + \
           ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]


def setting_str(r) -> str:
    return f"{r['method']} {r['param_name']} {fnum(r['param']):g}"


def summarize(out: Path, tables: dict, meta: dict) -> str:
    L = [f"# Work-precision and stability study ({meta['scale']} scale)", "",
         f"Command: `{meta['command']}`; {meta['date_utc']}; stickslip bench on "
         f"{meta['machine']}. CPU ratios are against RK4 at h = 1e-3 measured in the same "
         "run. Adaptive methods: atol = 1e-3 rtol.", ""]
    for key, title in (("trajectory_v0_0.015", "Trajectory error, V0 = 0.015, tau in [0, 200]"),
                       ("trajectory_v0_0.002", "Trajectory error, V0 = 0.002 (chaotic), "
                                               "tau in [0, 50] from a point of the attractor")):
        rows = tables.get(key)
        if not rows:
            continue
        chk = next(r for r in rows if r.get("verdict") == "reference_check")
        base = next(r for r in rows if r["method"] == "rk4" and fnum(r["param"]) == 1e-3)
        tgt = fnum(base["error"])
        L += [f"## {title}", "",
              f"Reference rk8pd rtol 1e-13; the independent check (RK4 h = 2.5e-5) differs "
              f"from it by {fnum(chk['error']):.2g}. RK4 h = 1e-3: error {tgt:.3g}, "
              f"{1e3 * fnum(base['cpu_median']):.1f} ms. Cheapest setting of each method with "
              "an error at most RK4 h = 1e-3's:", ""]
        L += md_table(["method (setting)", "error", "CPU / RK4(1e-3)", "rhs evals", "spread"],
                      [[setting_str(r), f"{fnum(r['error']):.2g}",
                        f"{fnum(r['cpu_ratio_rk4']):.3g}", r["rhs_evals"],
                        f"{fnum(r['cpu_min']) / fnum(r['cpu_median']):.2f}..."
                        f"{fnum(r['cpu_max']) / fnum(r['cpu_median']):.2f}"]
                       for r in cheapest_at(rows, tgt)])
        L += ["", f"![{key}]({key}.png)", ""]
    rows = tables.get("section")
    if rows:
        chk = next(r for r in rows if r.get("verdict") == "reference_check")
        base = next(r for r in rows if r["method"] == "rk4" and fnum(r["param"]) == 1e-3)
        tgt = fnum(base["error"])
        skip, keep = (20, 10) if meta["scale"] == "tiny" else (1000, 150)
        L += ["## Invariant: the periodic section at V0 = 0.015", "",
              f"{skip} crossings skipped, {keep} kept; Hausdorff distance in (X1, X2) to the "
              f"reference's points (rk8pd 1e-13; check {setting_str(chk)}: "
              f"{fnum(chk['error']):.2g}). RK4 h = 1e-3: {tgt:.2g} in "
              f"{fnum(base['cpu_median']):.2f} s. All runs:", ""]
        L += md_table(["method (setting)", "Hausdorff error", "index-matched error",
                       "CPU / RK4(1e-3)", "status"],
                      [[setting_str(r), f"{fnum(r['error']):.2g}", f"{fnum(r['error_end']):.2g}",
                        f"{fnum(r['cpu_ratio_rk4']):.3g}", r["status_name"]]
                       for r in rows if r.get("verdict") not in ("reference", "reference_check")])
        L += ["", "![section](section.png)", ""]
    rows = tables.get("lyapunov")
    if rows:
        ref = next(r for r in rows if r.get("verdict") == "reference")
        chk = next(r for r in rows if r.get("verdict") == "reference_check")
        L += [f"## Invariant: lambda_1 at V0 = {ref['v0']}", "",
              f"Reference rk8pd rtol 1e-10 over 5 T: {fnum(ref['lambda1']):.5f} +- "
              f"{fnum(ref['lambda1_se']):.5f}; check cvode (block) rtol 1e-8: "
              f"{fnum(chk['lambda1']):.5f} +- {fnum(chk['lambda1_se']):.5f} (z = "
              f"{fnum(chk['z']):.2f}). z = |difference| / combined se; z > 3 would be an "
              "integrator error beyond the statistics.", ""]
        L += md_table(["method (setting)", "lambda_1", "se", "z", "CPU / RK4(1e-3)"],
                      [[setting_str(r), f"{fnum(r['lambda1']):.5f}", f"{fnum(r['lambda1_se']):.5f}",
                        f"{fnum(r['z']):.2f}", f"{fnum(r['cpu_ratio_rk4']):.3g}"]
                       for r in rows if r.get("verdict") not in ("reference", "reference_check")])
        L += ["", "![lyapunov](lyapunov.png)", ""]
    rows = tables.get("stability")
    if rows:
        L += ["## Stability: eps against step or tolerance (V0 = 0.015, tau in [0, 200])", "",
              f"Verdicts: holds (relative error <= {HOLDS:g}), inaccurate (<= {WRONG:g}), "
              f"WRONG (> {WRONG:g} with a success status: nothing noticed), detected (our "
              "code returned a failure status). Reference at each eps: CVODE rtol 1e-12, "
              "checked by ARKODE's ESDIRK at rtol 1e-12.", ""]
        refs = [r for r in rows if r["verdict"] == "reference"]
        chks = {fnum(r["eps"]): r for r in rows if r["verdict"] == "reference_check"}
        L += md_table(["eps", "lambda_min along the reference", "reference check (rel.)",
                       "note"],
                      [[f"{fnum(r['eps']):g}", f"{fnum(r['lambda_min']):.4g}",
                        f"{fnum(chks[fnum(r['eps'])]['rel_error']):.2g}", r["note"]]
                       for r in refs])
        bad = [r for r in rows if r["verdict"] in ("WRONG", "detected", "inaccurate")]
        L += ["", "Every run that does not hold:", ""]
        L += md_table(["eps", "method (setting)", "verdict", "rel. error", "h lambda_min",
                       "what happened"],
                      [[f"{fnum(r['eps']):g}", setting_str(r), r["verdict"],
                        f"{fnum(r['rel_error']):.2g}", f"{fnum(r['h_lambda']):.3g}",
                        r["note"][:240]] for r in bad])
        L += ["", "![stability](stability.png)", ""]
    text = "\n".join(L) + "\n"
    (out / "summary.md").write_text(text)
    return text


# --- main -----------------------------------------------------------------------------------

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--quick", action="store_true", help="fewer settings (~3 min)")
    g.add_argument("--tiny", action="store_true", help="a correctness check (seconds)")
    ap.add_argument("--bench", default=str(ROOT / "build/bench/bench_work_precision"),
                    help="the C half (default build/bench/bench_work_precision)")
    ap.add_argument("--out", default=str(ROOT / "data/work_precision"), help="output directory")
    ap.add_argument("--reps", type=int, default=None, help="repeats per timed point")
    ap.add_argument("--only", default="model,trajectory,scipy,section,lyapunov,stability",
                    help="comma-separated parts to run")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--replot", action="store_true",
                    help="only redraw the charts and summary.md from the CSVs in --out")
    a = ap.parse_args(argv)
    scale = "tiny" if a.tiny else "quick" if a.quick else "full"
    reps = a.reps or {"tiny": 1, "quick": 3, "full": 5}[scale]
    parts = set(a.only.split(","))
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    bench = a.bench
    if not a.replot and not Path(bench).exists():
        raise SystemExit(f"work_precision: {bench} not found: build first "
                         "(meson compile -C build)")
    sc = ["--scale", scale]
    wall0 = time.time()
    meta = dict(command=" ".join([Path(sys.argv[0]).name] + (argv or sys.argv[1:])),
                date_utc=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
                machine=f"{platform.machine()}, {os.cpu_count()} cores, Python "
                        f"{platform.python_version()}", scale=scale, reps=reps)
    tables = {}
    if a.replot:
        old = json.loads((out / "meta.json").read_text())
        meta.update(old)   # the command and date of the run that made the CSVs
        scale = meta["scale"]
        for key in ("trajectory_v0_0.015", "trajectory_v0_0.002", "section", "lyapunov",
                    "stability"):
            if (out / f"{key}.csv").exists():
                with open(out / f"{key}.csv") as f:
                    tables[key] = list(csv.DictReader(f))
        parts = set()
    scenes = [("trajectory_v0_0.015", 0.015, 200 if scale != "tiny" else 20, None),
              ("trajectory_v0_0.002", 0.002, 50, Y0_CHAOTIC)]
    refs = {}
    if parts & {"trajectory", "scipy", "model"}:
        for key, v0, t_end, ta in scenes:
            refp = out / f"{key}_reference.csv"
            start = [] if ta is None else ["--y0", ",".join(f"{x:.17g}" for x in ta)]
            rows = run_c(bench, ["trajectory", *sc, "--v0", str(v0), "--t-end", str(t_end),
                                 *start, "--reps", str(reps),
                                 "--ref-out", str(refp)], key)
            tables[key] = rows
            refs[v0] = read_ref(refp)
    if "model" in parts:
        meta["model_check"] = check_model(bench, check_states(refs), out)
    if "scipy" in parts:
        b0 = c_baseline(bench, reps)
        if scale == "tiny":
            methods = [("LSODA", [1e-6]), ("DOP853", [1e-6])]
            budget = 5.0
        elif scale == "quick":
            methods = [("LSODA", [1e-6, 1e-8, 1e-10]), ("DOP853", [1e-6, 1e-8, 1e-10]),
                       ("Radau", [1e-6, 1e-8]), ("RK45", [1e-6, 1e-8])]
            budget = 8.0
        else:
            methods = [("LSODA", [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]),
                       ("DOP853", [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]),
                       ("Radau", [1e-4, 1e-6, 1e-8, 1e-10]),
                       ("RK45", [1e-4, 1e-6, 1e-8, 1e-10])]
            budget = 15.0
        srows = []
        for key, v0, t_end, ta in scenes:
            srows += scipy_runs(key, v0, refs[v0], methods, max(1, reps // 2 + 1)
                                if scale == "full" else reps, budget)
        b1 = c_baseline(bench, reps)
        base = statistics.median([b0["cpu_median"], b1["cpu_median"]])
        meta["scipy_baseline"] = dict(before=b0, after=b1, used=base)
        # The rhs in Python: its cost per call explains most of the ratios.
        rhs, _ = make_model(0.015, 1e-4)
        y = list(refs[0.015][len(refs[0.015]) // 2, 1:])
        c0 = time.process_time()
        for _ in range(20000):
            rhs(0.0, y)
        meta["python_rhs_us"] = 1e6 * (time.process_time() - c0) / 20000
        for r in srows:
            # The same-run C baseline of the trajectory scenes is for [0, 200] at
            # V0 = 0.015; the V0 = 0.002 scene's own C rows carry their own.
            own = next(x for x in tables[r["scene"]] if x["method"] == "rk4"
                       and fnum(x["param"]) == 1e-3)
            c_own = fnum(own["cpu_median"]) * base / fnum(
                next(x for x in tables["trajectory_v0_0.015"] if x["method"] == "rk4"
                     and fnum(x["param"]) == 1e-3)["cpu_median"])
            r["cpu_ratio_rk4"] = r["cpu_median"] / c_own
            r["note"] = (r["note"] or "") + " ratio against the C baseline run beside it"
        for key, *_ in scenes:
            tables[key] += [r for r in srows if r["scene"] == key]
        print(f"  scipy: C baseline {1e3 * b0['cpu_median']:.1f} / {1e3 * b1['cpu_median']:.1f}"
              f" ms before / after; Python rhs {meta['python_rhs_us']:.1f} us per call",
              file=sys.stderr)
    for key, *_ in scenes:
        if key in tables:
            write_csv(out / f"{key}.csv", tables[key])
    if "section" in parts:
        tables["section"] = run_c(bench, ["section", *sc], "section")
        write_csv(out / "section.csv", tables["section"])
    if "lyapunov" in parts:
        tables["lyapunov"] = run_c(bench, ["lyapunov", *sc], "lyapunov")
        write_csv(out / "lyapunov.csv", tables["lyapunov"])
    if "stability" in parts:
        tables["stability"] = run_c(bench, ["stability", *sc], "stability")
        write_csv(out / "stability.csv", tables["stability"])
    if not a.no_plots:
        for key, *_ in scenes:
            if key in tables:
                chk = next(r for r in tables[key] if r.get("verdict") == "reference_check")
                plot_wp(tables[key], key.replace("_", " "), out / f"{key}.png",
                        fnum(chk["error"]))
        if "section" in tables:
            chk = next(r for r in tables["section"] if r.get("verdict") == "reference_check")
            plot_wp(tables["section"], "periodic section V0 = 0.015: Hausdorff error of the "
                    "150 points after 1000", out / "section.png", fnum(chk["error"]),
                    ylabel="Hausdorff distance in (X1, X2)")
        if "lyapunov" in tables:
            plot_lyap(tables["lyapunov"], out / "lyapunov.png")
        if "stability" in tables:
            plot_stability(tables["stability"], out / "stability.png")
    if not a.replot:
        meta["wall_seconds"] = round(time.time() - wall0, 1)
    (out / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")
    summarize(out, tables, meta)
    print(f"work_precision: done in {meta['wall_seconds']:.0f} s: {out}/summary.md",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
