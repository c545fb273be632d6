"""A bounded, seeded fuzz of every subcommand's options (issue 13).

Each command's options come from its own --help (so a new option is fuzzed
as soon as it is documented); KINDS below says what each takes, for the
valid and the hostile values.  From a fixed seed, RUNS cases are made, each
the command's BASE settings (small enough that a run takes well under a
second under ASan) with one to three mutations: a hostile value for an
option (huge integers, 2^63 - 1, 2^61, negatives, 0, nan, inf, 1e999, "",
very long strings, wrong types, unicode and invalid UTF-8, lists with empty
fields or of the wrong length), a valid random value, a duplicated option,
an unknown option, a missing argument, an extra argument, -o onto a special
path (a directory, a missing directory, "", a FIFO, a device node made with
mknod, a symlink, names of 246-256 characters), a special node where the
sweep journal FILE.h5.partial goes, or a base setting dropped (its default
can make the run long: then it must answer SIGINT).

Each case runs alone in its own directory and must:
  - not die of a signal, print no sanitizer report, not hang;
  - exit 0, 2, 3, 4 or 130 (test_cli.py's contract);
  - on a non-zero exit: say why on stderr (exit 2: naming an option), and
    leave the directory as it was (no half-written output, no *.tmp-*),
    except the documented keepers: a sweep's journal FILE.h5.partial on
    exit 130, a sweep's file on exit 3 (its failed values are listed), the
    finished scenes of an interrupted `reproduce`;
  - on exit 0 with -o: a readable HDF5 file there, and nothing else new;
  - never replace a FIFO, device node, symlink or directory it was pointed
    at;
  - when it is still running at TIMEOUT: answer SIGINT with exit 130 within
    GRACE seconds, leaving nothing behind (no answer: a hang).

Then the systematic part (test_edges_* and the tests after them): each
edge that has broken before, on every command that has it -- integer
options at 2^60..2^63 - 1, -1 and 0; every special -o path; an unwritable
-o refused before the work (exit 4 before TIMEOUT); legal names of 246-255
characters written; every default that --help documents accepted as a
value; -q on every command; lists with an empty field refused; options that
contradict each other refused.

A failure prints the command exactly (shell-quoted, with the setup of its
directory) so that it can be rerun; STICKSLIP_FUZZ_CASE=I runs case I only.
The closing line counts the runs by exit code and by mutation category.
"""
import collections
import hashlib
import os
import random
import re
import shlex
import signal
import stat
import subprocess
import sys
import time

import h5py
import pytest

SEED = int(os.environ.get("STICKSLIP_FUZZ_SEED", "13"))
RUNS = int(os.environ.get("STICKSLIP_FUZZ_RUNS", "300"))
# Seconds a run may take before it gets SIGINT: the BASE runs take 0.05-0.3 s
# under ASan here, so 3 s is 10x that; a run past it is a long (or hung) one.
TIMEOUT = float(os.environ.get("STICKSLIP_FUZZ_TIMEOUT", "3"))
# Seconds from SIGINT to the exit: a sweep finishes its value under way, an
# HDF5 write its block; 5 s is "within a few seconds" of the brief.
GRACE = 5.0
ONLY = os.environ.get("STICKSLIP_FUZZ_CASE")

SANITIZER = ("ERROR: AddressSanitizer", "runtime error:", "LeakSanitizer",
             "ERROR: UndefinedBehaviorSanitizer", "AddressSanitizer:DEADLYSIGNAL",
             "ThreadSanitizer", "MemorySanitizer")
CONTRACT = {0, 2, 3, 4, 130}
SWEEPS = ("bifurcation", "lyapunov-sweep", "basins")
OUT = "out.h5"

# Settings that keep each run short (under ASan: < 0.3 s).
BASE = {
    "trajectory": ["--t-end", "1", "--dt-out", "0.1", "-q", "-o", OUT],
    "section": ["--skip", "2", "--keep", "3", "--max-time", "200", "-q", "-o", OUT],
    "bifurcation": ["--n", "2", "--skip", "2", "--keep", "3", "--max-time", "200",
                    "--threads", "1", "-q", "-o", OUT],
    "lyapunov": ["--t-transient", "10", "--t-total", "20", "--dt-ortho", "0.5", "-q",
                 "-o", OUT],
    "fixed-point": ["-o", OUT],
    "lyapunov-sweep": ["--n", "2", "--t-transient", "10", "--t-total", "20", "--dt-ortho",
                       "1", "--threads", "1", "-q", "-o", OUT],
    "basins": ["--nx", "2", "--ny", "2", "--max-time", "200", "--threads", "1", "-q",
               "-o", OUT],
    # the equilibrium branch over a short span (no integrator: milliseconds)
    "continue": ["--from", "0.05", "--to", "0.04", "--max-points", "5", "-q", "-o", OUT],
    # every valid reproduce runs for minutes: its cases end at TIMEOUT by SIGINT
    "reproduce": ["--no-plots", "-q", "--out", "rep"],
}
# How often each command comes, relative: a valid reproduce costs TIMEOUT.
WEIGHT = {"reproduce": 0.5}

PARAMS = ("a1 a2 a3 b1 b2 c1 c2 c3 c4 fg e1 e2 mu0 alpha beta eps v0").split()
METHODS = ("rk4 cvode rkck rk8pd rkf45 dopri5 rodas4 expo4 expo5 dopri5-exp arkode-erk "
           "arkode-esdirk").split()
# What each option takes: a kind, or ("choice", values).  Options not listed
# (a new one) are fuzzed with the generic hostile values only.
KINDS = {
    "--v0": "num", "--eps": "pos", "--set": "set", "--y0": "y0",
    "--method": ("choice", METHODS + ["cvode-dense"]), "--h": "pos", "--rtol": "tol",
    "--atol": "pos", "--jacobian": ("choice", ["analytic", "fd"]), "--max-steps": "int1",
    "--t-out-start": "nonneg", "--t-end": "pos", "--dt-out": "pos",
    "--var": ("choice", "X1 Y1 phi X2 V1 Z1 omega V2".split()),
    "--direction": ("choice", ["rising", "falling", "either"]),
    "--skip": "int0", "--keep": "int1", "--max-time": "pos",
    "--v0-min": "num", "--v0-max": "num", "--n": "int1", "--values": "values",
    "--start": ("choice", ["zero", "continue"]), "--threads": "int1", "--resume": "flag",
    "--tangent": ("choice", ["structured", "dense"]), "--t-transient": "nonneg",
    "--t-total": "pos", "--dt-ortho": "pos", "--ortho": ("choice", ["cgs", "mgs", "householder"]),
    "--exponents": "int1", "--last": ("choice", ["qr", "trace"]),
    "--precision": ("choice", ["double", "single"]), "--blocks": "int1", "--running": "int1",
    "--z": "pos", "--attractor": ("choice", ["off", "auto"]), "--orbit-rtol": "tol",
    "--model": ("choice", ["smooth", "nonsmooth"]),
    "--max-period": "int1", "--quiet-time": "nonneg", "--tol": "pos", "--max-iter": "int1",
    "--target-stderr": "pos", "--target-exponents": "int1", "--target-min-time": "nonneg",
    "--orbit-evals": "nonneg", "--replicas": "int1",
    "--param": ("choice", PARAMS), "--param2": ("choice", PARAMS), "--from": "num",
    "--to": "num", "--from2": "num", "--to2": "num", "--n2": "int1",
    "--scale": ("choice", ["quick", "paper"]), "--out": "dir", "--no-plots": "flag",
    "--python": "path", "-o": "path", "--output": "path", "-q": "flag", "--quiet": "flag",
    "--paper-method": "flag", "--values2": "values",
    "--x": ("choice", "X1 Y1 phi X2 V1 Z1 omega V2".split()),
    "--y": ("choice", "X1 Y1 phi X2 V1 Z1 omega V2".split()), "--x-range": "range",
    "--y-range": "range", "--nx": "int1", "--ny": "int1", "--random": "int1", "--seed": "int0",
    "--confirm": "int1", "--match-tol": "tol", "--check-time": "pos", "--fit-from": "nonneg",
    # continue's
    "--branch": ("choice", ["equilibrium", "orbit"]), "--crossings": "int1",
    "--search-time": "pos", "--search-crossings": "int1", "--ds": "pos", "--ds-min": "pos",
    "--ds-max": "pos", "--max-points": "int1", "--newton-tol": "tol", "--locate-tol": "tol",
    "--max-period-time": "pos", "--stop-at-instability": "flag", "--max-halvings": "int0",
    "--switch-pd": "flag", "--segments": "int1",
    "--switch-pd": "flag", "--cascade": "int1", "--cascade-max-crossings": "int1",
    "--cascade-max-branches": "int1",
}
# Valid values that keep a run short, per option (any command).
VALID = {
    "--v0": ["0.002", "0.01", "0.015", "0.032", "0.05", "-0.01", "0"],
    "--eps": ["1e-4", "1e-3", "1e-5"], "--h": ["0.001", "0.002", "0.0005"],
    "--rtol": ["1e-6", "1e-8", "0.5"], "--atol": ["1e-10", "1e-8", "1"],
    "--max-steps": ["1", "10", "100000", "10000000"],
    "--t-out-start": ["0", "0.5"], "--t-end": ["0.7", "1", "2"], "--dt-out": ["0.1", "0.25", "1"],
    "--skip": ["0", "1", "3"], "--keep": ["1", "2", "4"], "--max-time": ["1", "50", "200"],
    "--v0-min": ["0.001", "0.01"], "--v0-max": ["0.02", "0.05"], "--n": ["1", "2", "3"],
    "--values": ["0.01", "0.02,0.01", "0.05,0.001,0.03"], "--threads": ["1", "2"],
    "--t-transient": ["0", "5", "10"], "--t-total": ["10", "20"], "--dt-ortho": ["0.5", "1", "2"],
    "--exponents": ["1", "3", "8"], "--blocks": ["2", "4"], "--running": ["1", "5"],
    "--z": ["1", "3"], "--orbit-rtol": ["1e-11", "1e-8"], "--max-period": ["1", "10"],
    "--quiet-time": ["0", "100"], "--tol": ["1e-14", "1e-8"], "--max-iter": ["1", "10", "1000"],
    "--target-stderr": ["1e-3", "1"], "--target-exponents": ["1", "7"],
    "--target-min-time": ["0", "5"], "--orbit-evals": ["0", "1000", "50000000"],
    "--replicas": ["2", "3"],
    "--from": ["0.01"], "--to": ["0.02"], "--from2": ["0.4"], "--to2": ["0.5"], "--n2": ["1", "2"],
    "--y0": ["0,0,0,0,0,0,0,0", "0.01,0,0,0,0,0,0,0", "1e-3,-1e-3,0,0,0.01,0,0,0"],
    "--set": ["v0=0.01", "mu0=0.7", "eps=1e-3", "alpha=15.59"],
    "--out": ["rep", "rep2/sub"], "--python": ["/bin/false", "python3"],
    "--x-range": ["-0.05,0.05", "0,0.01", "0.01,0.01"], "--y-range": ["-0.05,0.05", "0,0.01"],
    "--nx": ["1", "2"], "--ny": ["1", "2"], "--random": ["1", "3"], "--seed": ["0", "7"],
    "--confirm": ["2", "16"], "--check-time": ["10", "100"], "--fit-from": ["0", "50"],
}
HUGE = ["9223372036854775807", "9223372036854775808", "-9223372036854775808",
        "2305843009213693952", "2305843009213693951", "4611686018427387904",
        "18446744073709551615", "4294967296", "2147483648", "2147483647", "1000000000",
        "1e18", "1e300"]
HOSTILE = HUGE + [
    "-1", "0", "-0", "nan", "-nan", "NaN", "inf", "-inf", "infinity", "1e999", "-1e999",
    "1e-320", "4.9e-324", "1e308", "1.7976931348623157e308", "", " ", "\t", "0x10", "0x1p-3",
    "1e7", "1.5", "1,5", "abc", "1 ", " 1", "+1", "1e", "e5", "--", "-", "'", "\"", "%s%n%s",
    "\\", "\u0663", "\u00e9t\u00e9", "\U0001f642" * 3, "\u202e1", "A" * 4096, "9" * 400,
    "0." + "0" * 400 + "1", b"\xff\xfe", b"1\xc0",
]
LISTS = [",", ",,,,,,,", "1,,2,3,4,5,6,7", ",1,2,3,4,5,6,7,8", "1,2,3,4,5,6,7,8,",
         "0,0,0,0,,0,0,0,0", "0,0,0,0,0,0,0", "0,0,0,0,0,0,0,0,0", "0,0,0,0,0,0,0,nan",
         "1e999,0,0,0,0,0,0,0", "0;0;0;0;0;0;0;0", "0 0 0 0 0 0 0 0", "0,0,0,0,0,0,0,x",
         ",".join(["0"] * 60000)]   # 120 kB: under exec's 128 KiB limit on one argument
RANGES = ["0.05,-0.05", "1", "0,1,2", "nan,1", "0,inf", "-1e999,0", "0,", ",0", "1e308,1e308"]
VALUE_LISTS = [",", "0.01,,0.02", ",0.01", "0.01,", "0.01,nan", "0.01,inf", "0.01,0.01",
               ",".join(["0.01"] * 20000), "0.01;0.02", "1e999"]
SETS = ["v0=", "=1", "v0", "v0==1", "v0=1=2", "V0=0.01", "zeta=1", "eps=0", "eps=-1",
        "v0=nan", "v0=inf", "v0=0.01,eps=1", "a1=1e999", "mu0= 1", " v0=1", "v0=0x1",
        "eps=" + "1" * 400]
UNKNOWN = ["--bogus", "--t_end", "--T-end", "-x", "-Q", "---", "--=1", "--output-file",
           "--v0=", "--help=1", "--quiet=yes", "--resume=1", "-", "--\u00e9", "-oq"]


def command_options(exe, cmd):
    """{option: takes an argument} from `stickslip CMD --help`."""
    r = subprocess.run([exe, cmd, "--help"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr
    opts = {}
    for line in r.stdout.splitlines():
        if not re.match(r"  -", line):
            continue
        head = re.split(r"\s{2,}", line.strip())[0]
        for m in re.finditer(r"(-[a-z]|--[a-z0-9][a-z0-9-]*)(?:,| ([A-Z][A-Za-z0-9_=.,]*))?",
                             head):
            opts[m.group(1)] = m.group(2) is not None
        if head.startswith("-o, --output"):
            opts["-o"] = True
    for o in ("-h", "--help"):
        opts.pop(o, None)   # prints the help and exits 0: not worth a run
    return opts


def kind_of(opt):
    return KINDS.get(opt, "any")


def valid_value(rng, opt):
    k = kind_of(opt)
    if isinstance(k, tuple):
        return rng.choice(k[1])
    if opt in VALID:
        return rng.choice(VALID[opt])
    return {"num": "0.01", "pos": "1", "nonneg": "0", "tol": "1e-6", "int1": "1",
            "int0": "0", "path": OUT, "dir": "rep"}.get(k, "1")


def hostile_value(rng, opt):
    k = kind_of(opt)
    pools = [HOSTILE]
    if k in ("y0", "range"):
        pools.append(LISTS + RANGES)
    if k == "values":
        pools.append(VALUE_LISTS)
    if k == "set":
        pools += [SETS, [f"{p}={v}" for p in PARAMS for v in ("1e308", "-1e308", "0")]]
    if isinstance(k, tuple):
        pools.append([c.upper() for c in k[1]] + [c + " " for c in k[1]] +
                     [c[:-1] for c in k[1] if len(c) > 1] + [",".join(k[1])])
    if k in ("int1", "int0"):
        pools.append(["1.0", "1e3", "10e0", "0x7fffffffffffffff", "077", "-9223372036854775809",
                      "99999999999999999999999"])
    return rng.choice(rng.choice(pools))


# --- special paths: what a case's directory holds before the run -----------------------

def make_special(rundir, kind, name):
    """Create `name` in rundir as `kind`; returns a shell line that does the same."""
    p = rundir / name
    if kind == "dir":
        p.mkdir()
        return f"mkdir {shlex.quote(name)}"
    if kind == "fifo":
        os.mkfifo(p)
        return f"mkfifo {shlex.quote(name)}"
    if kind in ("null", "zero"):
        minor = 3 if kind == "null" else 5
        if os.geteuid() == 0:
            os.mknod(p, 0o666 | stat.S_IFCHR, os.makedev(1, minor))
            return f"mknod {shlex.quote(name)} c 1 {minor}"
        os.mkfifo(p)   # no mknod without root: a FIFO is the next hardest node
        return f"mkfifo {shlex.quote(name)}"
    if kind == "symlink":
        (rundir / "target.h5").write_bytes(b"previous target")
        os.symlink("target.h5", p)
        return f"printf 'previous target' > target.h5 && ln -s target.h5 {shlex.quote(name)}"
    if kind == "dangling":
        os.symlink("nowhere/x.h5", p)
        return f"ln -s nowhere/x.h5 {shlex.quote(name)}"
    if kind == "dirlink":
        (rundir / "realdir").mkdir()
        os.symlink("realdir", p)
        return f"mkdir realdir && ln -s realdir {shlex.quote(name)}"
    if kind == "file":
        p.write_bytes(b"previous result")
        return f"printf 'previous result' > {shlex.quote(name)}"
    if kind == "garbage":
        p.write_bytes(bytes(range(256)) * 64)
        return f"head -c 16384 /dev/urandom > {shlex.quote(name)}  # any garbage"
    raise ValueError(kind)


# -o targets: (label, the -o value, the node made there first or None)
OUTPUTS = [
    ("dir", "d.h5", "dir"), ("missing-dir", "no/such/dir/x.h5", None), ("empty", "", None),
    ("fifo", "f.h5", "fifo"), ("device-null", "null.h5", "null"),
    ("device-zero", "zero.h5", "zero"), ("symlink", "link.h5", "symlink"),
    ("dangling-symlink", "dangling.h5", "dangling"), ("dir-symlink", "dl.h5", "dirlink"),
    ("existing-file", "old.h5", "file"), ("trailing-slash", "out.h5/", None),
    ("file-as-dir", "old.h5/x.h5", "file"), ("dot", ".", None), ("dotdot", "..", None),
    ("name-246", "n" * 243 + ".h5", None), ("name-250", "n" * 247 + ".h5", None),
    ("name-255", "n" * 252 + ".h5", None), ("name-256", "n" * 253 + ".h5", None),
    ("unicode", "\u00e9t\u00e9-\U0001f642.h5", None), ("newline", "a\nb.h5", None),
    ("dash", "-o", None), ("long-path", "/".join(["d" * 200] * 25) + "/x.h5", None),   # > PATH_MAX
]
JOURNAL_NODES = ["dir", "fifo", "null", "zero", "symlink", "dangling", "garbage", "file"]


class Case:
    def __init__(self, index, cmd, args, setup, cats, blame, special):
        self.index, self.cmd, self.args, self.setup = index, cmd, args, setup
        self.cats, self.blame, self.special = cats, blame, special


def set_option(args, opt, value):
    """args with opt set to value: replaced where it is, else appended."""
    args = list(args)
    if opt in args and opt != "--set":
        i = args.index(opt)
        if kind_of(opt) == "flag":
            return args
        args[i + 1] = value
        return args
    return args + ([opt] if kind_of(opt) == "flag" else [opt, value])


def make_case(index, cmd, opts, rundir):
    rng = random.Random(f"{SEED}:{index}")
    args = list(BASE[cmd])
    setup, cats, blame, special = [], [], set(), {}
    with_arg = [o for o, a in opts.items() if a]
    out_opt = "--out" if cmd == "reproduce" else "-o"
    categories = ["hostile"] * 5 + ["valid"] * 2 + ["dup", "unknown", "missing", "extra",
                                                   "output", "output", "equals", "drop"]
    if cmd in SWEEPS:
        categories += ["journal", "resume"]
    if cmd == "reproduce":   # a valid one runs to the timeout: fewer of those
        categories = [c for c in categories if c not in ("valid", "drop")]
    for _ in range(rng.choice((1, 1, 1, 2, 2, 3))):
        cat = rng.choice(categories)
        cats.append(cat)
        if cat == "hostile":
            o = rng.choice(with_arg)
            args = set_option(args, o, hostile_value(rng, o))
            blame.add(o)
        elif cat == "valid":
            o = rng.choice(list(opts))
            args = set_option(args, o, valid_value(rng, o))
            blame.add(o)
        elif cat == "dup":
            o = rng.choice(with_arg)
            v = valid_value(rng, o) if rng.random() < 0.6 else hostile_value(rng, o)
            args = args + [o, v]
            blame.add(o)
        elif cat == "unknown":
            u = rng.choice(UNKNOWN)
            args.insert(rng.randrange(len(args) + 1), u)
            blame.add(u.split("=")[0])
        elif cat == "missing":
            o = rng.choice(with_arg)
            args = args + [o]
            blame.add(o)
        elif cat == "extra":
            x = rng.choice(["extra", "out2.h5", "0.01", "\u00e9", "--"])
            if x == "--":
                args = args + ["--", "-q"]
                blame.add("-q")
            else:
                args = args + [x]
                blame.add(x)
        elif cat == "equals":   # --opt=value and unique prefixes (getopt_long's)
            # not the output (the "output" mutations' business): given as -o
            # beside it, --outpu=X would be a second output, the last winning,
            # where this harness looks for the first
            o = rng.choice([o for o in with_arg if o.startswith("--")
                            and o not in ("--output", "--out")])
            v = valid_value(rng, o) if rng.random() < 0.5 else hostile_value(rng, o)
            if isinstance(v, bytes):
                v = "1"
            form = rng.choice([f"{o}={v}", f"{o[:max(3, len(o) - 1)]}={v}"])
            if o in args and o != "--set":
                i = args.index(o)
                del args[i:i + 2]
            args = args + [form]
            blame.update({o, form.split("=")[0]})
        elif cat == "drop":
            drops = [i for i, a in enumerate(args) if a.startswith("-") and a not in
                     ("-o", "--out", "-q")]
            if drops:
                i = rng.choice(drops)
                blame.add(args[i])
                del args[i:i + (2 if opts.get(args[i]) else 1)]
        elif cat in ("output", "journal", "resume"):
            if cat == "output":
                label, value, node = rng.choice(OUTPUTS)
            elif cat == "journal":
                label, value, node = "journal-" + (n := rng.choice(JOURNAL_NODES)), OUT, n
            else:
                label, value, node = "resume-missing-journal", OUT, None
            cats[-1] = f"{cat}:{label}"
            name = value + ".partial" if cat == "journal" else value
            if node and not (rundir / name.rstrip("/").split("/")[0]).exists():
                setup.append(make_special(rundir, node, name.split("/")[0]))
                if node not in ("file", "garbage"):   # a regular file may be replaced
                    special[name.split("/")[0]] = node
            if cat == "resume":
                args = args + ["--resume"]
            elif out_opt in args and cat == "output":
                args[args.index(out_opt) + 1] = value
            elif cat == "output":
                args = args + [out_opt, value]
            blame.update({"-o", "--output", out_opt, value})
    return Case(index, cmd, args, setup, cats, blame, special)


# --- running and judging -----------------------------------------------------------------

def snapshot(d):
    """relative path -> (type, content hash for regular files), not following links."""
    out = {}
    for top, dirs, files in os.walk(d):
        for n in dirs + files:
            p = os.path.join(top, n)
            st = os.lstat(p)
            h = None
            if stat.S_ISREG(st.st_mode):
                with open(p, "rb") as f:
                    h = hashlib.sha256(f.read()).hexdigest()
            out[os.path.relpath(p, d)] = (stat.S_IFMT(st.st_mode), h)
    return out


def arg_text(a):
    if isinstance(a, bytes):
        try:
            a = a.decode()
        except UnicodeDecodeError:
            return "$'" + "".join(f"\\x{b:02x}" if b > 127 or b < 32 else chr(b) for b in a) + "'"
    if len(a) > 200 and len(set(a)) <= 3:   # "A" * 4096: say how it is made
        return f"\"$(python3 -c 'print({a[:1]!r}*{len(a)},end=\"\")')\"" if len(set(a)) == 1 \
            else shlex.quote(a)
    return shlex.quote(a)


def command_text(exe, case, rundir):
    pre = " && ".join(["mkdir -p /tmp/fuzz-case && cd /tmp/fuzz-case"] + case.setup)
    return f"{pre} && {shlex.quote(exe)} {case.cmd} " + " ".join(arg_text(a) for a in case.args) \
        + f"   # case {case.index}, seed {SEED}, [{', '.join(case.cats)}] (ran in {rundir})"


def effective(args, names):
    """The value of the last of `names` in args (getopt: the last one wins), or None."""
    val = None
    for i, a in enumerate(args):
        if isinstance(a, bytes):
            continue
        if a in names and i + 1 < len(args):
            val = os.fsdecode(args[i + 1])
        for n in names:
            if n.startswith("--") and a.startswith(n + "="):
                val = a[len(n) + 1:]
    return val if isinstance(val, str) else None


def child_env(sanitized):
    env = dict(os.environ)
    asan = env.get("ASAN_OPTIONS", "")
    # A request above 2 GiB fails as malloc on a smaller machine would (NULL,
    # which the program must handle) instead of taking this shared machine's
    # memory; detect_leaks as CI has it.
    env["ASAN_OPTIONS"] = ":".join(x for x in (asan, "allocator_may_return_null=1",
                                               "max_allocation_size_mb=2048",
                                               "detect_leaks=1") if x)
    env["UBSAN_OPTIONS"] = env.get("UBSAN_OPTIONS") or "halt_on_error=1:print_stacktrace=1"
    env["LC_ALL"] = "C.UTF-8"
    return env


def limit_memory(sanitized):
    def pre():
        signal.signal(signal.SIGINT, signal.SIG_DFL)   # even when CI ignores it
        if not sanitized:   # ASan reserves terabytes of address space: no RLIMIT_AS there
            import resource
            resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    return pre


def h5_readable(path):
    try:
        with h5py.File(path, "r") as f:
            return "kind" in f.attrs or len(f.keys()) > 0
    except Exception:   # noqa: BLE001 -- any failure to read is the finding
        return False


_last_err = ""


def run_case(exe, case, rundir, sanitized):
    """Run one case; returns (exit code or "hang", list of problems, time taken)."""
    global _last_err
    before = snapshot(rundir)
    argv = [exe, case.cmd, *case.args]
    t0 = time.monotonic()
    p = subprocess.Popen(argv, cwd=rundir, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=child_env(sanitized),
                         preexec_fn=limit_memory(sanitized))
    interrupted, problems = False, []
    try:
        out, err = p.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        interrupted = True
        p.send_signal(signal.SIGINT)
        try:
            out, err = p.communicate(timeout=GRACE)
        except subprocess.TimeoutExpired:
            p.kill()
            out, err = p.communicate()
            _last_err = err.decode(errors="replace")
            return "hang", [f"hang: no exit {GRACE:g} s after SIGINT (sent at {TIMEOUT:g} s)"], ""
    err = err.decode(errors="replace")
    _last_err = err
    rc = p.returncode
    elapsed = time.monotonic() - t0
    if rc < 0:
        problems.append(f"killed by signal {-rc} ({signal.Signals(-rc).name})")
    for s in SANITIZER:
        if s in err:
            problems.append(f"sanitizer report: {s}")
            break
    if rc >= 0 and rc not in CONTRACT:
        problems.append(f"exit {rc}: outside the contract {sorted(CONTRACT)}")
    if interrupted and rc not in (0, 130):
        problems.append(f"exit {rc} after SIGINT: expected 130")
    if not interrupted and rc == 130:
        problems.append("exit 130 without an interrupt")
    if rc != 0 and not err.strip():
        problems.append(f"exit {rc} without a message on stderr")
    # exit 2 names what it refuses: an option, or the argument ("unexpected
    # argument 'x'"); any option of the command counts (a derived bound
    # names the option it bounds, which may be a default)
    named = [a for a in case.args if isinstance(a, str) and len(a) >= 2] + sorted(case.blame)
    if rc == 2 and not any(b in err for b in named) \
            and not re.search(r"(^|[\s'(])(-[a-zA-Z]\b|--[a-z0-9-]+)", err):
        problems.append("exit 2 but the message names no option")

    after = snapshot(rundir)
    out_opt = ("--out",) if case.cmd == "reproduce" else ("-o", "--output")
    target = effective(case.args, out_opt)
    target_rel = os.path.normpath(target) if target else None
    new = {k for k in after if k not in before}
    changed = {k for k in before if k in after and after[k] != before[k]}
    gone = {k for k in before if k not in after}
    tmp = sorted(k for k in after if ".tmp-" in k)
    if tmp:
        problems.append(f"temporary files left: {tmp}")
    for name, node in case.special.items():
        if name in gone or name in changed:
            problems.append(f"{name!r} (a {node}) was replaced or removed")
    allowed = set()
    if rc == 130 and case.cmd in SWEEPS and target_rel:
        allowed.add(target_rel + ".partial")
    if rc == 3 and case.cmd in SWEEPS and target_rel:
        allowed.add(target_rel)
    if rc == 0 and target_rel:
        allowed.add(target_rel)
        if os.path.islink(os.path.join(rundir, target_rel)):   # written through the link
            allowed.add(os.path.relpath(os.path.realpath(os.path.join(rundir, target_rel)),
                                        rundir))
    if case.cmd == "reproduce" and rc != 2:
        # its --out directory, created if missing, keeps the finished scenes
        # when a later one is interrupted or fails: each must be whole
        allowed |= {k for k in new if after[k][0] in (stat.S_IFDIR, stat.S_IFREG)}
        for k in new:
            if k.endswith(".h5") and after[k][0] == stat.S_IFREG and \
                    not h5_readable(os.path.join(rundir, k)):
                problems.append(f"reproduce left {k!r}, not a readable HDF5 file")
    unexpected = sorted((new | changed | gone) - allowed - set(case.special))
    if rc == 0 and target_rel and case.cmd != "reproduce":
        resolved = os.path.join(rundir, target)
        if not os.path.isfile(resolved) or not h5_readable(resolved):
            problems.append(f"exit 0 but -o {target!r} is not a readable HDF5 file")
    if rc == 3 and case.cmd in SWEEPS and target_rel in new and \
            not h5_readable(os.path.join(rundir, target)):
        problems.append(f"exit 3 and {target!r} written but not readable")
    if unexpected:
        what = "changed or left" if rc != 0 else "new or changed besides the output"
        problems.append(f"exit {rc}: files {what}: {unexpected[:5]}")
    return rc, problems, f"{elapsed:.1f} s"


@pytest.fixture(scope="module")
def options(exe):
    return {cmd: command_options(exe, cmd) for cmd in BASE}


def test_help_lists_options(options):
    """The fuzz takes its options from --help: a parse that finds none (the
    help's layout changed) would fuzz nothing."""
    for cmd, opts in options.items():
        assert len(opts) >= 4, (cmd, opts)
        assert ("--out" if cmd == "reproduce" else "-o") in opts, (cmd, opts)
        for o in opts:
            assert o in KINDS, f"{cmd} {o}: a new option? give it a kind in KINDS"


def test_base_settings_are_valid_and_short(exe, tmp_path, options, pytestconfig):
    """The BASE settings must succeed quickly, else every case measures them."""
    for cmd, args in BASE.items():
        if cmd == "reproduce":
            continue
        d = tmp_path / cmd
        d.mkdir()
        t = time.monotonic()
        r = subprocess.run([exe, cmd, *args], cwd=d, capture_output=True, text=True,
                           timeout=60)
        assert r.returncode == 0, (cmd, r.stderr)
        assert time.monotonic() - t < TIMEOUT, cmd


def say(pytestconfig, text):
    """A line in the log even when the test passes (pytest captures print)."""
    tr = pytestconfig.pluginmanager.get_plugin("terminalreporter")
    if tr is not None:
        tr.write_line(text)
    else:
        sys.stderr.write(text + "\n")


def test_fuzz_cli(exe, tmp_path, options, pytestconfig):
    with open(exe, "rb") as f:
        sanitized = b"__asan_init" in f.read()
    names = list(BASE)
    weights = [WEIGHT.get(c, 1.0) for c in names]
    picker = random.Random(SEED)
    plan = [picker.choices(names, weights)[0] for _ in range(RUNS)]
    codes, cats = collections.Counter(), collections.Counter()
    failures, t0 = [], time.monotonic()
    for i, cmd in enumerate(plan):
        if ONLY is not None and i != int(ONLY):
            continue
        rundir = tmp_path / f"case{i:04d}"
        rundir.mkdir()
        case = make_case(i, cmd, options[cmd], rundir)
        cats.update(c.split(":")[0] for c in case.cats)
        cats.update(c for c in case.cats if ":" in c)
        rc, problems, took = run_case(exe, case, rundir, sanitized)
        codes[rc] += 1
        if problems:
            failures.append(f"{command_text(exe, case, rundir)}\n    exit {rc} after {took}: "
                            + "; ".join(problems))
    n = sum(codes.values())
    crashes = sum(1 for f in failures if "signal" in f or "sanitizer" in f)
    hangs = codes.get("hang", 0)
    summary = (f"fuzz: {n} runs (seed {SEED}, {time.monotonic() - t0:.0f} s), exit codes "
               f"{dict(sorted(codes.items(), key=str))}, {crashes} crashes, {hangs} hangs, "
               f"{len(failures)} failing\n  mutations: "
               + ", ".join(f"{k} {v}" for k, v in sorted(cats.items())))
    say(pytestconfig, "\n" + summary)
    assert not failures, f"{len(failures)} of {n} fuzz runs broke the contract " \
        f"(rerun one with STICKSLIP_FUZZ_CASE=I):\n" + "\n".join(failures) + "\n" + summary


# --- the systematic part: each known edge on every command that has it ------------------
# The random cases above hit an edge on one command at a time; these go
# through the edges that have broken before (issue 13's list) on every
# command, each with the checks of run_case and the expectation noted.

def run_table(exe, tmp_path, rows, title, pytestconfig=None):
    """rows: (cmd, args, setup kind/name or None, expect(rc, err, rundir) -> problem or None)."""
    with open(exe, "rb") as f:
        sanitized = b"__asan_init" in f.read()
    failures, codes = [], collections.Counter()
    for i, (cmd, args, node, expect) in enumerate(rows):
        rundir = tmp_path / f"row{i:03d}"
        rundir.mkdir()
        setup, special = [], {}
        if node:
            kind, name = node
            setup.append(make_special(rundir, kind, name))
            if kind not in ("file", "garbage"):
                special[name] = kind
        case = Case(i, cmd, args, setup, [title], {"-o", "--output"}, special)
        rc, problems, took = run_case_full(exe, case, rundir, sanitized)
        codes[rc] += 1
        if not problems and expect:
            p = expect(rc, case.err, rundir)
            if p:
                problems.append(p)
        if problems:
            failures.append(f"{command_text(exe, case, rundir)}\n    exit {rc} after {took}: "
                            + "; ".join(problems))
    summary = f"{title}: {len(rows)} runs, exit codes {dict(sorted(codes.items(), key=str))}, " \
              f"{len(failures)} failing"
    if pytestconfig is not None:
        say(pytestconfig, "\n" + summary)
    assert not failures, f"{len(failures)} of {len(rows)} runs failed:\n" + "\n".join(failures)


def run_case_full(exe, case, rundir, sanitized):
    """run_case, keeping stderr on the case for the expectations."""
    rc, problems, took = run_case(exe, case, rundir, sanitized)
    case.err = _last_err
    return rc, problems, took


def with_output(cmd, out, extra=()):
    """BASE[cmd] with -o (or reproduce's --out) set to out, extra appended."""
    args = list(BASE[cmd])
    o = "--out" if cmd == "reproduce" else "-o"
    args[args.index(o) + 1] = out
    return args + list(extra)


H5_COMMANDS = [c for c in BASE if c != "reproduce"]
# Settings that make each run take minutes: an -o that cannot be written must
# be refused before this work, not after (exit 4 within TIMEOUT).
LONG = {"trajectory": ["--t-end", "1e5"], "section": ["--max-time", "1e6", "--keep", "100000"],
        "bifurcation": ["--n", "100", "--skip", "1000"],
        "lyapunov": ["--t-total", "1e5", "--t-transient", "1e4"],
        "fixed-point": [], "lyapunov-sweep": ["--n", "50", "--t-total", "1e4"],
        "basins": ["--nx", "50", "--ny", "50", "--max-time", "1e5"],
        "continue": ["--branch", "orbit", "--from", "0.02", "--to", "0.015", "--max-points",
                     "1000"]}


def test_edges_integers(exe, tmp_path, options, pytestconfig):
    """Defects: an integer option near 2^61..2^63 overflowing a size or a
    sum (bifurcation --keep 2^61: keep * 9 * 8 bytes wraps, a segfault;
    section --keep 2^63-1: skip + keep, a signed overflow), accepted
    negatives.  Any exit in the contract is fine; crashes, sanitizer
    reports, hangs and leftovers are not."""
    values = ["9223372036854775807", "2305843009213693952", "4611686018427387904",
              "1152921504606846976", "-1", "0"]
    rows = []
    for cmd in H5_COMMANDS:
        for o, k in sorted(KINDS.items()):
            if o in options[cmd] and k in ("int0", "int1"):
                for v in values:
                    rows.append((cmd, set_option(BASE[cmd], o, v), None, None))
    run_table(exe, tmp_path, rows, "integer edges", pytestconfig)


REPRODUCE_BAD_OUT = ("empty", "fifo", "device-null", "existing-file", "file-as-dir",
                     "dangling-symlink", "name-256", "long-path")


def test_edges_output_paths(exe, tmp_path, options, pytestconfig):
    """Defects: -o onto a FIFO, a device node or a symlink replaced by a
    regular file (the rename of the temporary over it), a journal left
    behind when -o is a directory, a crash on an odd path."""
    rows = []
    for cmd in BASE:
        for label, value, node in OUTPUTS:
            # a valid --out DIR runs reproduce to the timeout: only the bad ones
            if cmd == "reproduce" and label not in REPRODUCE_BAD_OUT:
                continue
            rows.append((cmd, with_output(cmd, value),
                         (node, value.split("/")[0]) if node else None, None))
    run_table(exe, tmp_path, rows, "output paths", pytestconfig)


def test_unwritable_output_refused_before_computing(exe, tmp_path, pytestconfig):
    """Defect: -o '' or -o DIR (or a missing directory, a name too long)
    found out only when the result is renamed into place, after all the
    work: the run must end with exit 4 (or 2) before TIMEOUT, not be
    interrupted there."""
    def refused(rc, err, d):
        return None if rc in (2, 4) else f"exit {rc}: expected 2 or 4 before any computing"
    rows = []
    for cmd in H5_COMMANDS:
        for label, value, node in [("empty", "", None), ("dir", "d.h5", "dir"),
                                   ("missing-dir", "no/such/x.h5", None),
                                   ("name-256", "n" * 253 + ".h5", None),
                                   ("fifo", "f.h5", "fifo")]:
            rows.append((cmd, with_output(cmd, value, LONG[cmd]),
                         (node, value) if node else None, refused))
    run_table(exe, tmp_path, rows, "unwritable -o", pytestconfig)


def test_long_file_names_are_written(exe, tmp_path, pytestconfig):
    """Defect: a legal name of 246-255 characters refused because the
    temporary name (NAME.tmp-PID) is longer than NAME_MAX = 255."""
    def written(rc, err, d):
        return None if rc == 0 else f"exit {rc}: a legal file name must be written"
    rows = [(cmd, with_output(cmd, "n" * (n - 3) + ".h5"), None, written)
            for cmd in H5_COMMANDS for n in (246, 250, 255)]
    run_table(exe, tmp_path, rows, "long names", pytestconfig)


def test_documented_defaults_are_accepted(exe, tmp_path, options, pytestconfig):
    """Defect: an option refusing the value its own --help gives as the
    default (--max-steps 1e7: 'expected a whole number').  The default may
    make the run long: then SIGINT at TIMEOUT and exit 130 is fine; exit 2
    is not."""
    def accepted(rc, err, d):
        return f"exit 2: the documented default refused: {err.strip()[:200]}" if rc == 2 \
            else None
    rows = []
    for cmd in H5_COMMANDS:   # reproduce's only default is its --out directory
        r = subprocess.run([exe, cmd, "--help"], capture_output=True, text=True, timeout=30)
        text = re.sub(r"\n {4,}", " ", r.stdout)   # one line per option
        for m in re.finditer(r"^  (--[a-z0-9-]+) .*?\(default ([^,;)\s]+)[,;)\s]", text, re.M):
            o, v = m.group(1), m.group(2)
            if o in DEFAULT_DEPENDS or (cmd, o) in SWEPT_BY_DEFAULT \
                    or not re.match(r"^[-+0-9.e]+$|^[A-Za-z][A-Za-z0-9-]*$", v):
                continue
            rows.append((cmd, set_option(BASE[cmd], o, v), None, accepted))
    assert len(rows) > 20, rows
    run_table(exe, tmp_path, rows, "documented defaults", pytestconfig)


# Defaults that hold only with other settings: --blocks' is "32, or
# T/dt-ortho when that is smaller"; --n2 belongs to --param2 (and its
# "(default 10)" is on --param2's line); bifurcation's shared Model help
# lists --v0, but V0 is the swept parameter there (refused, rightly), and
# so it is in lyapunov-sweep, whose --param defaults to v0, and in continue,
# whose continued parameter is v0 by default; continue's --crossings belongs
# to --branch orbit --start y0, its --cascade-max-crossings and
# --cascade-max-branches to --cascade N.
DEFAULT_DEPENDS = {"--blocks", "--n2", "--param2", "--crossings", "--cascade-max-crossings",
                   "--cascade-max-branches"}
SWEPT_BY_DEFAULT = {("bifurcation", "--v0"), ("lyapunov-sweep", "--v0"), ("continue", "--v0")}


def test_every_command_takes_quiet(exe, tmp_path, pytestconfig):
    """Defect: a command without -q/--quiet (fixed-point), so a script that
    passes -q to every command gets exit 2."""
    def ok(rc, err, d):
        return None if rc == 0 else f"exit {rc}: -q/--quiet refused: {err.strip()[:200]}"
    rows = []
    for cmd in H5_COMMANDS:
        base = [a for a in BASE[cmd] if a != "-q"]
        rows += [(cmd, base + ["-q"], None, ok), (cmd, base + ["--quiet"], None, ok)]
    run_table(exe, tmp_path, rows, "-q everywhere", pytestconfig)


# Lists that strtok would read as the right count by skipping an empty field.
EMPTY_FIELDS = ["0,,0,0,0,0,0,0,0", ",0,0,0,0,0,0,0,0", "0,0,0,0,0,0,0,0,", "0,0,0,0,0,0,0,0,,"]


def test_lists_with_empty_fields_refused(exe, tmp_path, options, pytestconfig):
    """Defect: --y0 '0,,0,0,0,0,0,0,0' (9 fields, one empty) or --values
    '0.01,,0.02' accepted as if the empty field were not there."""
    def refused(rc, err, d):
        return None if rc == 2 else f"exit {rc}: a list with an empty field must be refused"
    rows = []
    for cmd in H5_COMMANDS:
        if "--y0" in options[cmd]:
            rows += [(cmd, BASE[cmd] + ["--y0", v], None, refused) for v in EMPTY_FIELDS]
    rows += [("bifurcation", BASE["bifurcation"] + ["--values", v], None, refused)
             for v in ("0.01,,0.02", ",0.01", "0.01,", "0.01,0.02,,")]
    run_table(exe, tmp_path, rows, "empty list fields", pytestconfig)


# Options that contradict each other: the run must refuse (exit 2, naming
# both), not quietly use one of them.
CONFLICTS = [
    ("bifurcation", ["--values", "0.01,0.02", "--n", "5"]),
    ("bifurcation", ["--values", "0.01,0.02", "--v0-min", "0.03"]),
    ("bifurcation", ["--values", "0.01,0.02", "--v0-max", "0.03"]),
    ("bifurcation", ["--v0", "0.02"]),   # the swept parameter set as well
    ("bifurcation", ["--set", "v0=0.02"]),
    ("bifurcation", ["--start", "continue", "--threads", "2"]),
    ("lyapunov-sweep", ["--v0", "0.02"]),   # the swept v0
    ("lyapunov-sweep", ["--param", "mu0", "--param2", "mu0", "--from", "0.3", "--to", "0.4",
                        "--from2", "0.3", "--to2", "0.4"]),
    ("basins", ["--random", "5", "--nx", "3"]),   # random starts have no grid
    ("basins", ["--x", "X2", "--y", "X2"]),
    ("trajectory", ["--v0", "0.01", "--set", "v0=0.02"]),
    ("trajectory", ["--eps", "1e-4", "--set", "eps=1e-3"]),
]


def test_conflicting_options_refused(exe, tmp_path, pytestconfig):
    """Defect: two options that say different things and one silently wins
    (--values and --n: the --n ignored)."""
    def refused(rc, err, d):
        return None if rc == 2 else f"exit {rc}: conflicting options must be refused (exit 2)"
    rows = [(cmd, BASE[cmd] + extra, None, refused) for cmd, extra in CONFLICTS]
    run_table(exe, tmp_path, rows, "conflicts", pytestconfig)
