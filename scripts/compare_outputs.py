#!/usr/bin/env python3
"""compare_outputs.py BIN_A BIN_B -- the same commands with two stickslip
binaries, and every HDF5 file they write compared bitwise.

For a change that must not change behaviour (a refactoring, a move of code
between layers): each command of the set below runs once with BIN_A and
once with BIN_B, into two directories, and the two files are compared
dataset by dataset and attribute by attribute, every value by its bytes
(so -0.0 differs from 0.0 and NaN equals NaN of the same bits).  Left out,
because they differ between any two runs: the attributes created_utc,
command_line (it names the binary), those about time (cpu_seconds,
cpu_seconds_this_run, wall_seconds and any name with "seconds" or "timing"),
source_revision (it names each binary's commit) and the datasets of CPU time (any name
with "cpu_seconds").  Both sides must also agree on the exit status and on which objects
and attributes exist -- except the attributes a newer writer adds (NEW_ATTRS: `units` and
`columns` on every dataset, the library versions and the source revision in the
provenance): one of those on B's side only is not a difference, and where both sides have
it, it is compared.  The storage (chunks, compression filters) is not compared: a value
reads the same whatever the filters; test_h5_format.py checks the filters.

The set covers every subcommand, several methods (fixed step, the GSL and
hand-written adaptive pairs, Rosenbrock, exponential, CVODE, ARKODE), both
sweep start modes and directions, 1 and 2 threads, a 2-D Lyapunov map;
with --reproduce also `reproduce --no-plots` (a few minutes).  A case may
give other arguments to BIN_B (a new spelling of the same request: the
sweep vocabulary's --param/--from/--to against --v0-min/--v0-max).

Exit status 0 when every file agrees, 1 when one differs (each difference
is printed), 2 on bad usage.

  scripts/compare_outputs.py /tmp/before/stickslip build/src/cli/stickslip
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

import h5py

QUICK_SEC = ["--skip", "20", "--keep", "8"]
LYAP = ["--t-transient", "200", "--t-total", "400", "--dt-ortho", "1"]
SWEEP_LYAP = ["--t-transient", "100", "--t-total", "200", "--dt-ortho", "2"]

# (name, arguments for both, or (arguments for A, arguments for B)); the
# output goes to -o OUT/name.h5 (reproduce: --out OUT/name).
CASES = [
    ("traj_rk4", ["trajectory", "--t-end", "50", "--dt-out", "0.1"]),
    ("traj_rkck", ["trajectory", "--method", "rkck", "--v0", "0.032", "--t-end", "100"]),
    ("traj_dopri5", ["trajectory", "--method", "dopri5", "--t-end", "100", "--t-out-start", "20"]),
    ("traj_cvode", ["trajectory", "--method", "cvode", "--t-end", "100"]),
    ("traj_cvode_fd", ["trajectory", "--method", "cvode", "--jacobian", "fd", "--t-end", "50"]),
    ("traj_rodas4", ["trajectory", "--method", "rodas4", "--t-end", "50", "--eps", "1e-5"]),
    ("traj_expo5", ["trajectory", "--method", "expo5", "--t-end", "50"]),
    ("traj_dopri5exp", ["trajectory", "--method", "dopri5-exp", "--t-end", "50"]),
    ("traj_arkerk", ["trajectory", "--method", "arkode-erk", "--t-end", "50"]),
    ("traj_arkesdirk", ["trajectory", "--method", "arkode-esdirk", "--t-end", "50"]),
    ("traj_set", ["trajectory", "--set", "mu0=0.3", "--set", "c2=0.1", "--y0",
                  "0.1,0,0,0,0,0,0,0", "--t-end", "30"]),
    ("sec_rk4", ["section"] + QUICK_SEC),
    ("sec_rkck_falling", ["section", "--method", "rkck", "--direction", "falling",
                          "--var", "X1"] + QUICK_SEC),
    ("sec_dopri5exp", ["section", "--method", "dopri5-exp", "--rtol", "1e-9",
                       "--atol", "1e-11", "--v0", "0.032"] + QUICK_SEC),
    ("sec_cvode_short", ["section", "--method", "cvode", "--max-time", "100"] + QUICK_SEC),
    ("bif_rk4_t1", ["bifurcation", "--n", "4", "--threads", "1"] + QUICK_SEC),
    ("bif_rk4_t2", ["bifurcation", "--n", "4", "--threads", "2"] + QUICK_SEC),
    ("bif_rkck_t2", ["bifurcation", "--method", "rkck", "--n", "5", "--v0-min", "0.01",
                     "--v0-max", "0.04", "--threads", "2"] + QUICK_SEC),
    ("bif_values", ["bifurcation", "--method", "dopri5", "--values", "0.032,0.002,0.015",
                    "--threads", "2"] + QUICK_SEC),
    ("bif_down_continue", ["bifurcation", "--method", "rkck", "--n", "3", "--v0-min", "0.03",
                           "--v0-max", "0.01", "--start", "continue"] + QUICK_SEC),
    ("bif_cvode_either", ["bifurcation", "--method", "cvode", "--n", "3", "--direction",
                          "either", "--threads", "2"] + QUICK_SEC),
    ("lyap_cvode", ["lyapunov"] + LYAP),
    ("lyap_rk4_qr", ["lyapunov", "--method", "rk4", "--last", "qr", "--ortho", "mgs"] + LYAP),
    ("lyap_paper", ["lyapunov", "--paper-method", "--v0", "0.002"] + LYAP),
    ("lyap_rkck_house", ["lyapunov", "--method", "rkck", "--ortho", "householder",
                         "--exponents", "4", "--tangent", "dense"] + LYAP),
    ("lyap_single", ["lyapunov", "--method", "cvode-dense", "--precision", "single",
                     "--last", "trace"] + LYAP),
    ("lyap_attractor", ["lyapunov", "--v0", "0.05", "--attractor", "auto",
                        "--t-transient", "2000", "--t-total", "4000"]),
    ("lsw_t1", ["lyapunov-sweep", "--n", "3", "--threads", "1"] + SWEEP_LYAP),
    ("lsw_t2", ["lyapunov-sweep", "--n", "3", "--threads", "2"] + SWEEP_LYAP),
    ("lsw_mu0_down", ["lyapunov-sweep", "--param", "mu0", "--from", "0.3", "--to", "0.2",
                      "--n", "2", "--method", "rk4", "--threads", "2"] + SWEEP_LYAP),
    ("lsw_2d", ["lyapunov-sweep", "--n", "2", "--param2", "eps", "--from2", "1e-4",
                "--to2", "2e-4", "--n2", "2", "--threads", "2"] + SWEEP_LYAP),
    ("lsw_attractor", ["lyapunov-sweep", "--n", "2", "--from", "0.045", "--to", "0.05",
                       "--attractor", "auto", "--threads", "2"] + SWEEP_LYAP),
    # the sweep vocabulary: the old spelling with A, the new with B
    ("bif_spelling", (["bifurcation", "--method", "rkck", "--n", "3", "--v0-min", "0.01",
                       "--v0-max", "0.04", "--threads", "2"] + QUICK_SEC,
                      ["bifurcation", "--method", "rkck", "--n", "3", "--param", "v0", "--from",
                       "0.01", "--to", "0.04", "--threads", "2"] + QUICK_SEC)),
    ("bif_spelling_down", (["bifurcation", "--method", "rkck", "--n", "3", "--v0-min", "0.04",
                            "--v0-max", "0.01", "--start", "continue"] + QUICK_SEC,
                           ["bifurcation", "--method", "rkck", "--n", "3", "--from", "0.04",
                            "--to", "0.01", "--start", "continue"] + QUICK_SEC)),
    ("lsw_values", (["lyapunov-sweep", "--n", "2", "--threads", "2"] + SWEEP_LYAP,
                    ["lyapunov-sweep", "--values", "0.001,0.05", "--threads", "2"] + SWEEP_LYAP)),
    # the nonsmooth limit (nonsmooth-dopri5: switches, sections on its extension)
    ("traj_nonsmooth", ["trajectory", "--model", "nonsmooth", "--t-end", "200"]),
    ("sec_nonsmooth", ["section", "--model", "nonsmooth"] + QUICK_SEC),
    ("bif_nonsmooth_t2", ["bifurcation", "--model", "nonsmooth", "--values",
                          "0.002,0.015,0.025,0.032", "--threads", "2"] + QUICK_SEC),
    ("fp_default", ["fixed-point"]),
    ("fp_guess", ["fixed-point", "--v0", "0.05", "--y0", "0.1,0,0,0,0,0,0,0"]),
    ("cont_eq", ["continue", "--from", "0.05", "--to", "0.03"]),
    ("cont_orbit", ["continue", "--branch", "orbit", "--from", "0.02", "--to", "0.0199"]),
    ("cont_orbit_segments", ["continue", "--branch", "orbit", "--from", "0.032", "--to",
                             "0.0319", "--segments", "4", "--max-points", "3"]),
    ("lyap_target", ["lyapunov", "--v0", "0.002", "--attractor", "off", "--t-transient", "100",
                     "--t-total", "4000", "--target-stderr", "3e-3", "--target-exponents", "3",
                     "--target-min-time", "1000"]),
    ("lyap_target_nonsmooth", ["lyapunov", "--model", "nonsmooth", "--v0", "0.002",
                               "--attractor", "off", "--t-transient", "100", "--t-total", "4000",
                               "--target-stderr", "3e-3", "--target-exponents", "3",
                               "--target-min-time", "1000"]),
    ("cont_nonsmooth", ["continue", "--model", "nonsmooth", "--branch", "orbit", "--from",
                        "0.02", "--to", "0.0199"]),
]

REPRODUCE = ("reproduce", ["reproduce", "--no-plots"])

SKIP_ATTRS = {"created_utc", "command_line", "source_revision"}
# Attributes B may have and A not: what the writer added since (issue 15).
NEW_ATTRS = {"units", "columns", "sundials_version", "gsl_version",
             "hdf5_version", "max_halvings"}
SKIP_DATASETS = {"cpu_seconds"}


def skip_dataset(name):
    """CPU times (cpu_seconds, attractor_cpu_seconds, ...): never the same twice."""
    return name in SKIP_DATASETS or "cpu_seconds" in name


def skip_attr(name):
    return name in SKIP_ATTRS or "seconds" in name or "timing" in name


def as_bytes(v):
    a = np.asarray(v)
    if a.dtype.kind == "O":
        return repr(a.tolist()).encode()
    return a.dtype.str.encode() + repr(a.shape).encode() + a.tobytes()


def compare_files(fa, fb, where):
    diffs = []
    with h5py.File(fa, "r") as a, h5py.File(fb, "r") as b:
        def objects(f):
            out = {"/": f["/"]}
            f.visititems(lambda n, o: out.__setitem__("/" + n, o))
            return out
        oa, ob = objects(a), objects(b)
        for name in sorted(set(oa) ^ set(ob)):
            diffs.append(f"{where}: {name} only in {'A' if name in oa else 'B'}")
        for name in sorted(set(oa) & set(ob)):
            xa, xb = oa[name], ob[name]
            ka = {k for k in xa.attrs if not skip_attr(k)}
            kb = {k for k in xb.attrs if not skip_attr(k)}
            for k in sorted(ka ^ kb):
                if k in kb and k in NEW_ATTRS:
                    continue   # added by B's newer writer
                diffs.append(f"{where}: {name} attribute {k} only in {'A' if k in ka else 'B'}")
            for k in sorted(ka & kb):
                if as_bytes(xa.attrs[k]) != as_bytes(xb.attrs[k]):
                    diffs.append(f"{where}: {name} attribute {k}: {xa.attrs[k]!r} != {xb.attrs[k]!r}")
            if hasattr(xa, "shape") and hasattr(xb, "shape"):
                if skip_dataset(name.rsplit("/", 1)[-1]):
                    continue
                va, vb = xa[()], xb[()]
                if as_bytes(va) != as_bytes(vb):
                    diffs.append(f"{where}: {name}: values differ")
    return diffs


def run(binary, args, cwd):
    p = subprocess.run([binary] + args, cwd=cwd, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout, p.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bin_a")
    ap.add_argument("bin_b")
    ap.add_argument("--reproduce", action="store_true",
                    help="also reproduce --no-plots (minutes)")
    ap.add_argument("--only", help="comma-separated case names")
    ap.add_argument("--same-args", action="store_true",
                    help="give B the same arguments as A (two binaries from before the "
                    "sweep vocabulary)")
    ap.add_argument("--keep", help="keep the outputs in this directory")
    opt = ap.parse_args()
    cases = list(CASES) + ([REPRODUCE] if opt.reproduce else [])
    if opt.only:
        want = set(opt.only.split(","))
        cases = [c for c in cases if c[0] in want]
    top = opt.keep or tempfile.mkdtemp(prefix="compare_outputs.")
    dirs = [os.path.join(top, s) for s in ("A", "B")]
    for d in dirs:
        os.makedirs(d, exist_ok=True)
    bins = [os.path.abspath(opt.bin_a), os.path.abspath(opt.bin_b)]
    failed = 0
    for name, args in cases:
        both = args if isinstance(args, tuple) else (args, args)
        if opt.same_args:
            both = (both[0], both[0])
        files, codes = [], []
        for side in range(2):
            argv = list(both[side])
            if argv[0] == "reproduce":
                argv += ["--out", name, "-q"]
            else:
                argv += ["-q", "-o", name + ".h5"]
            code, out, err = run(bins[side], argv, dirs[side])
            codes.append((code, err.strip()))
        if codes[0][0] != codes[1][0]:
            print(f"{name}: exit status {codes[0][0]} != {codes[1][0]}\n  A: {codes[0][1]}\n"
                  f"  B: {codes[1][1]}")
            failed += 1
            continue
        if name == "reproduce":
            pairs = sorted(f for f in os.listdir(os.path.join(dirs[0], name)) if f.endswith(".h5"))
            fb = sorted(f for f in os.listdir(os.path.join(dirs[1], name)) if f.endswith(".h5"))
            diffs = [] if pairs == fb else [f"{name}: files {pairs} != {fb}"]
            for f in pairs:
                if f in fb:
                    diffs += compare_files(os.path.join(dirs[0], name, f),
                                           os.path.join(dirs[1], name, f), f"{name}/{f}")
        else:
            fa, fb = (os.path.join(d, name + ".h5") for d in dirs)
            if not os.path.exists(fa) or not os.path.exists(fb):
                diffs = [] if os.path.exists(fa) == os.path.exists(fb) else \
                    [f"{name}: a file only on one side"]
            else:
                diffs = compare_files(fa, fb, name)
        status = "same" if not diffs else "DIFFERENT"
        print(f"{name}: exit {codes[0][0]}, {status}")
        for d in diffs:
            print("  " + d)
        failed += bool(diffs)
    print(f"{len(cases) - failed} of {len(cases)} cases bitwise the same"
          f" (outputs in {top})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
