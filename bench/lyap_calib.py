#!/usr/bin/env python3
"""lyap_calib.py -- are the Lyapunov error bars calibrated?  (issue 16)

N independent realizations of `stickslip lyapunov` at a chaotic row (initial
states X1(0) = 1e-4 (r + 1), the rest zero; the transient makes them
independent samples of the attractor), each keeping F fine batch means
(--blocks F).  For every exponent and for <tr J> the spread of
z_r = (x_r - pooled mean) / se_r over the realizations, sqrt(sum z^2 / (N - 1)),
is ~1 when the error bars se_r are right, for several estimators of se_r
computed here from the same fine batches:

  batch32   batch means over 32 batches (the library's estimator before issue 16)
  batch8    the same over 8 batches (4x longer)
  sokal     the integrated autocorrelation time tau of the F fine means with
            Sokal's automatic window (the smallest W with W >= c tau(W),
            c = 5), se^2 = var tau / F (Sokal 1997; emcee's autocorr)
  library   the `stderr` the binary wrote (whatever it computes)

and the mean of each estimator against the realizations' spread ("sd runs").

  .venv/bin/python bench/lyap_calib.py --exe build/src/cli/stickslip \\
      --v0 0.01 --n 32 --t 1e5 --out data/lyap_chart/calib_T1e5_v0.01.txt
Extra `stickslip lyapunov` arguments after `--`.  Two methods' pooled means
over the same realizations (each run with --save FILE.npz):
  .venv/bin/python bench/lyap_calib.py --compare A.npz B.npz [OUT.txt]
(A and B may each be several files joined by '+': their realizations pooled.)
"""
import argparse
import concurrent.futures as cf
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def run_one(exe, v0, t, blocks, r, extra, tmp):
    out = os.path.join(tmp, "r%03d.h5" % r)
    y0 = "%.17g,0,0,0,0,0,0,0" % (1e-4 * (r + 1))
    cmd = ["nice", "-n", "5", exe, "lyapunov", "--v0", str(v0), "--attractor", "off",
           "--t-total", str(t), "--blocks", str(blocks), "--y0", y0, "-q", "-o", out] + extra
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.stderr.write("run %d failed: %s\n" % (r, p.stderr))
        return None
    with h5py.File(out) as f:
        g = f["/lyapunov"]
        res = {
            "bm": g["block_means"][()],
            "edges": g["block_edges"][()],
            "ex": g["exponents"][()],
            "se": g["stderr"][()],
            "div": g.attrs["mean_divergence"],
            "div_se": g.attrs["mean_divergence_stderr"],
        }
    os.unlink(out)
    return res


def se_batches(x, w, nb):
    """Weighted batch means over nb groups of consecutive fine batches."""
    F = len(x)
    idx = (np.arange(F) * nb) // F
    W = np.bincount(idx, weights=w, minlength=nb)
    m = np.bincount(idx, weights=x * w, minlength=nb) / W
    wt = W / W.sum()
    mean = np.sum(wt * m)
    return np.sqrt(np.sum(wt ** 2 * (m - mean) ** 2) * nb / (nb - 1))


def se_sokal(x, c=5.0):
    """Sokal's windowed integrated autocorrelation time of the fine means."""
    F = len(x)
    d = x - x.mean()
    v = np.dot(d, d) / F
    if v == 0:
        return 0.0, 1.0
    # autocovariance by FFT
    n2 = 1 << (2 * F - 1).bit_length()
    fx = np.fft.rfft(d, n2)
    acov = np.fft.irfft(fx * np.conj(fx), n2)[:F] / F
    rho = acov / acov[0]
    tau = 1.0
    for W in range(1, F):
        tau = 1.0 + 2.0 * np.sum(rho[1:W + 1])
        if W >= c * tau:
            break
    tau = max(tau, 1e-9)
    return np.sqrt(v * tau / F), tau


def load_pooled(paths):
    """The realizations of one method: npz files joined ("A.npz+B.npz")."""
    ex = [np.load(p)["ex"] for p in paths.split("+")]
    return np.concatenate(ex)


def compare(a_path, b_path, out):
    """Two methods' pooled means over the same realizations (npz of --save):
    the difference in units of its standard error, sqrt(sd_a^2 + sd_b^2) /
    sqrt(N) (the realizations are independent: the honest error bar, whatever
    the runs' own batch means say)."""
    a, b = {"ex": load_pooled(a_path)}, {"ex": load_pooled(b_path)}
    lines = ["pooled comparison: A = %s (%d runs), B = %s (%d runs)"
             % (a_path, len(a["ex"]), b_path, len(b["ex"]))]
    k = a["ex"].shape[1]
    lines.append("%-4s %13s %11s %13s %11s %7s" % ("i", "mean A", "se A", "mean B", "se B", "z"))
    for i in range(k):
        xa, xb = a["ex"][:, i], b["ex"][:, i]
        sa, sb = xa.std(ddof=1) / np.sqrt(len(xa)), xb.std(ddof=1) / np.sqrt(len(xb))
        z = (xa.mean() - xb.mean()) / np.hypot(sa, sb)
        lines.append("%-4d %+13.6g %11.3g %+13.6g %11.3g %+7.2f" % (i + 1, xa.mean(), sa, xb.mean(),
                                                                 sb, z))
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if out:
        with open(out, "w") as f:
            f.write(text)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--compare":
        compare(sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else None)
        return
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default="build/src/cli/stickslip")
    ap.add_argument("--v0", type=float, default=0.01)
    ap.add_argument("--n", type=int, default=32)
    ap.add_argument("--first", type=int, default=0, help="the first realization's r")
    ap.add_argument("--t", type=float, default=1e5)
    ap.add_argument("--blocks", type=int, default=1024)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out")
    ap.add_argument("--save", help="npz of every run's fine batch means")
    ap.add_argument("extra", nargs="*")
    a = ap.parse_args()
    extra = a.extra or ["--method", "dopri5-exp", "--rtol", "1e-8"]
    with tempfile.TemporaryDirectory(prefix="lyap_calib_") as tmp:
        with cf.ThreadPoolExecutor(a.jobs) as ex:
            futs = [ex.submit(run_one, a.exe, a.v0, a.t, a.blocks, r, extra, tmp)
                    for r in range(a.first, a.first + a.n)]
            runs = [f.result() for f in futs]
    runs = [r for r in runs if r is not None]
    N = len(runs)
    k = runs[0]["ex"].shape[0]
    if a.save:
        np.savez(a.save, bm=np.array([r["bm"] for r in runs]),
                 edges=np.array([r["edges"] for r in runs]),
                 ex=np.array([r["ex"] for r in runs]), se=np.array([r["se"] for r in runs]))
    lines = []
    P = lines.append
    P("Calibration of the error bars: stickslip lyapunov --v0 %g --t-total %g --blocks %d %s"
      % (a.v0, a.t, a.blocks, " ".join(extra)))
    P("%d realizations X1(0) = 1e-4 (r + 1); spread = sqrt(sum z^2 / (N - 1)), "
      "z = (x - pooled mean) / se: ~1 when se is right" % N)
    P("")
    P("%-4s %12s %10s | %9s %9s %9s %9s | %6s %6s %6s %6s | %7s"
      % ("i", "pooled", "sd runs", "se b32", "se b8", "se sokal", "se lib",
         "b32", "b8", "sokal", "lib", "tau"))
    est = ["b32", "b8", "sokal", "lib"]
    tot = {e: [] for e in est}
    for i in range(k + 1):
        if i < k:
            xs = np.array([r["ex"][i] for r in runs])
            fine = [r["bm"][:, i] for r in runs]
            lib = np.array([r["se"][i] for r in runs])
            name = str(i + 1)
        else:
            xs = np.array([r["div"] for r in runs])
            lib = np.array([r["div_se"] for r in runs])
            fine = None
            name = "trJ"
        w = [np.diff(r["edges"]) for r in runs]
        if fine is None:
            # the divergence's fine means: not written; from lambda sums? use lib only
            se = {"b32": lib * np.nan, "b8": lib * np.nan, "sokal": lib * np.nan, "lib": lib}
            taus = np.full(N, np.nan)
        else:
            s32 = np.array([se_batches(f, ww, 32) for f, ww in zip(fine, w)])
            s8 = np.array([se_batches(f, ww, 8) for f, ww in zip(fine, w)])
            so = [se_sokal(f) for f in fine]
            se = {"b32": s32, "b8": s8, "sokal": np.array([s for s, _ in so]), "lib": lib}
            taus = np.array([t for _, t in so])
        m = xs.mean()
        sd = xs.std(ddof=1)
        spr = {}
        for e in est:
            z = (xs - m) / se[e]
            spr[e] = np.sqrt(np.sum(z ** 2) / (N - 1))
            if i < k - 1 or (i == k - 1 and "trace" not in " ".join(extra)):
                if i < k - 1:
                    tot[e].append(z ** 2)
        P("%-4s %+12.6g %10.3g | %9.3g %9.3g %9.3g %9.3g | %6.2f %6.2f %6.2f %6.2f | %7.1f"
          % (name, m, sd, np.nanmean(se["b32"]), np.nanmean(se["b8"]), np.nanmean(se["sokal"]),
             np.mean(se["lib"]), spr["b32"], spr["b8"], spr["sokal"], spr["lib"],
             np.nanmean(taus)))
    P("")
    P("pooled over lambda_1..%d: " % (k - 1)
      + ", ".join("%s %.2f" % (e, np.sqrt(np.sum(tot[e]) / ((N - 1) * len(tot[e]))))
                  for e in est))
    P("(tau: Sokal's integrated autocorrelation time in fine batches of %.0f)"
      % (a.t / a.blocks))
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
