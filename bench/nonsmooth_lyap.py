#!/usr/bin/env python3
"""bench/nonsmooth_lyap.py -- Lyapunov spectra of the nonsmooth limit against the smooth
model's as eps shrinks, side by side in one run.

    nice -n 5 .venv/bin/python bench/nonsmooth_lyap.py [build/src/cli/stickslip] [--t-total T]

Through the command line (each run a child process; CPU = the file's cpu_seconds, the
run's own thread):
  - the limit (`lyapunov --model nonsmooth --attractor off`: its time average,
    nonsmooth-dopri5 for the state, rk8pd for the tangent vectors, rtol 1e-8 the
    command's default) and the smooth model's default time average (dopri5-exp rtol
    1e-8) at eps = 1e-4, 1e-5, 1e-6,
  - at the chaotic V0 = 0.002 and 0.01 (Table 1), from the zero state, T = 1e5 after
    1e4 (the paper's window; --t-total to change T);
  - and at V0 = 0.02 (periodic) `--attractor auto` (the exact Floquet exponents) of the
    limit and of the smooth model at eps = 1e-5.
Prints lambda_1..7 with their batch-means standard errors, the difference limit - smooth
in combined standard errors, lambda_8, the sum rule's residual, CPU; and writes the
table to data/nonsmooth/lyapunov_vs_eps.txt.
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(exe, args, tmp, name):
    out = os.path.join(tmp, name + ".h5")
    r = subprocess.run([exe, "lyapunov", "-q", *args, "-o", out], capture_output=True,
                       text=True)
    if r.returncode != 0:
        sys.exit(f"stickslip lyapunov {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    with h5py.File(out, "r") as f:
        g = f["lyapunov"]
        lam = g["exponents"][:]
        se = g["stderr"][:] if "stderr" in g else np.full(8, np.nan)
        return dict(lam=lam, se=se, res=g.attrs.get("sum_rule_residual", np.nan),
                    cpu=f.attrs["cpu_seconds"], period=g.attrs.get("period", np.nan))


def main():
    argv = sys.argv[1:]
    T = 1e5
    if "--t-total" in argv:
        i = argv.index("--t-total")
        T = float(argv[i + 1])
        del argv[i:i + 2]
    exe = argv[0] if argv else os.path.join(ROOT, "build", "src", "cli", "stickslip")
    lines = []

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    with tempfile.TemporaryDirectory() as tmp:
        for v0 in (0.002, 0.01):
            common = ["--v0", str(v0), "--attractor", "off", "--t-total", repr(T)]
            lim = run(exe, ["--model", "nonsmooth", *common], tmp, f"lim{v0}")
            say(f"V0 = {v0}, T = {T:g} after 1e4, the zero state; lambda_i +- batch-means se")
            say(f"  {'':14s}" + "".join(f"{'lambda_' + str(i + 1):>19s}" for i in range(7))
                + f"{'lambda_8':>12s}{'sum res.':>11s}{'CPU s':>8s}")
            row = lambda name, r: say(  # noqa: E731
                f"  {name:14s}" + "".join(f"  {l:+.4e}+-{s:.0e}" for l, s in
                                          zip(r['lam'][:7], r['se'][:7]))
                + f"{r['lam'][7]:12.4g}{r['res']:11.1e}{r['cpu']:8.2f}")
            row("limit", lim)
            for eps in (1e-4, 1e-5, 1e-6):
                sm = run(exe, [*common, "--eps", repr(eps)], tmp, f"sm{v0}_{eps}")
                row(f"eps {eps:g}", sm)
                z = (lim["lam"][:7] - sm["lam"][:7]) / np.hypot(lim["se"][:7], sm["se"][:7])
                say(f"  {'  (lim-sm)/se':14s}" + "".join(f"{x:19.2f}" for x in z))
            say()
        say("V0 = 0.02, --attractor auto (Floquet exponents of the periodic orbit)")
        for name, args in (("limit", ["--model", "nonsmooth"]), ("eps 1e-5", ["--eps", "1e-5"])):
            r = run(exe, ["--v0", "0.02", *args], tmp, "p" + name.replace(" ", ""))
            say(f"  {name:9s} T = {r['period']:.7f} " + " ".join(f"{l:+.6e}" for l in r["lam"])
                + f"  CPU {r['cpu']:.2f} s")
    path = os.path.join(ROOT, "data", "nonsmooth", "lyapunov_vs_eps.txt")
    with open(path, "w") as f:
        f.write("# nice -n 5 .venv/bin/python bench/nonsmooth_lyap.py\n")
        f.write("\n".join(lines) + "\n")
    print(f"(written {os.path.relpath(path, ROOT)})")


if __name__ == "__main__":
    main()
