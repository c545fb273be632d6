"""Hardening of the `stickslip` command line (issue 13).

The contract of tests/python/test_cli.py holds: exit 0 ok, 2 bad usage or
input with a message naming the option and the accepted range, 3 solver
failure, 4 output error, 130 interrupted; a failed run leaves no output and
no temporary file.  Each test here names the defect of the code before
issue 13 that it catches (every one of them fails on that code, commit
90008c2).
"""
import os
import time
import signal
import re
import resource
import shutil
import stat
import subprocess
import sys

import h5py
import numpy as np
import pytest

from stickslip._h5.h5read import text  # stickslip writes fixed-length strings: bytes in h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))

# Cheap settings: the tests are about the options, not the dynamics.
BIF = ["--threads", "1", "--skip", "2", "--keep", "3", "--max-time", "50", "-q"]
LSW = ["--t-transient", "10", "--t-total", "10", "--dt-ortho", "1", "--threads", "1", "-q"]
NAME_MAX = 255   # Linux's longest file name on every file system tmp_path may be on


def leftovers(d):
    return sorted(p.name for p in d.iterdir())


def under_asan(exe):
    """The sanitizer build: RLIMIT_AS and ASan's shadow memory do not mix."""
    r = subprocess.run(["ldd", exe], capture_output=True, text=True)
    return "libasan" in r.stdout


# ---- 1, 2: --skip/--keep bounds and size overflow ----

def test_keep_size_overflow_refused_not_a_segfault(run, tmp_path):
    """Defect: n x keep x 8 bytes wrapped (keep = 2^61), malloc got a tiny
    size and the NaN fill wrote past it: exit 139.  --keep 999999999999 was
    an allocation-size error under ASan.  Both are refused by the bound."""
    out = tmp_path / "o.h5"
    for keep in ("2305843009213693952", "999999999999"):
        r = run("bifurcation", "--n", "2", *BIF[:2], "--skip", "2", "--keep", keep,
                "--max-time", "50", "-q", "-o", out)
        assert r.returncode == 2, (keep, r.returncode, r.stderr)
        assert f"--keep: expected a whole number in 1..1e9, got '{keep}'" in r.stderr
    assert leftovers(tmp_path) == []


def test_results_larger_than_memory_refused_before_computing(run, tmp_path):
    """Defect: an allowed --keep whose results exceed the memory was a
    plain "out of memory" (or, under ASan, a crash); now the sizes are
    checked first and the message names --n and --keep."""
    r = run("bifurcation", "--n", "2", *BIF[:2], "--skip", "2", "--keep", "999999999",
            "--max-time", "50", "-q", "-o", tmp_path / "o.h5")
    assert r.returncode == 2, r.stderr
    assert "--n x --keep" in r.stderr and "memory" in r.stderr
    assert leftovers(tmp_path) == []


def test_out_of_memory_is_a_message(run, exe, tmp_path):
    """The contract for a size that fits the machine but not the process
    (RLIMIT_AS of 1 GiB, 7.2 GB of results): exit 2 with a message, no
    crash, nothing left.  (Held before issue 13 too; kept as the contract.)"""
    if under_asan(exe):
        pytest.skip("ASan reserves terabytes of shadow memory: RLIMIT_AS would kill it")

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    r = run("bifurcation", "--n", "100", *BIF[:2], "--skip", "2", "--keep", "1000000",
            "--max-time", "50", "-q", "-o", tmp_path / "o.h5", preexec_fn=limit)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "out of memory" in r.stderr
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("args, opt, rng", [
    (["--keep", "9223372036854775807", "--skip", "2"], "--keep", "1..1e9"),
    (["--skip", "9223372036854775807", "--keep", "1"], "--skip", "0..1e9"),
])
def test_section_skip_plus_keep_cannot_overflow(run, tmp_path, args, opt, rng):
    """Defect: skip + keep was signed overflow (UB); the normal build
    printed "skip + keep = -9223372036854775807"."""
    r = run("section", *args, "--max-time", "10", "-q", "-o", tmp_path / "o.h5")
    assert r.returncode == 2, r.stderr
    assert f"{opt}: expected a whole number in {rng}" in r.stderr
    assert leftovers(tmp_path) == []


def test_section_at_the_bounds_sums_correctly(run, tmp_path):
    """Defect: the largest accepted skip and keep must still add up (2e9
    fits a long); before issue 13 "1e9" was refused as not a whole number."""
    out = tmp_path / "o.h5"
    r = run("section", "--skip", "1e9", "--keep", "1e9", "--max-time", "1", "-q", "-o", out)
    assert r.returncode == 0, r.stderr
    assert "skip + keep = 2000000000" in r.stderr
    with h5py.File(out) as f:
        assert text(f["/section"].attrs["status"]) == "short"


# ---- 3, 4: what -o may name ----

def cheap(cmd, out):
    """A cheap run of cmd writing out."""
    return {
        "trajectory": ["trajectory", "--t-end", "1", "-q", "-o", out],
        "section": ["section", "--skip", "0", "--keep", "1", "--max-time", "10", "-q",
                    "-o", out],
        "bifurcation": ["bifurcation", "--n", "2", *BIF, "-o", out],
        "lyapunov": ["lyapunov", "--t-transient", "10", "--t-total", "10", "--dt-ortho", "1",
                     "-q", "-o", out],
        "fixed-point": ["fixed-point", "--v0", "0.05", "-q", "-o", out],
        "lyapunov-sweep": ["lyapunov-sweep", "--n", "2", *LSW, "-o", out],
    }[cmd]


WRITERS = ("trajectory", "section", "bifurcation", "lyapunov", "fixed-point", "lyapunov-sweep")


@pytest.mark.parametrize("cmd", WRITERS)
def test_fifo_is_not_replaced(run, tmp_path, cmd):
    """Defect: -o renamed the HDF5 file over whatever the path named: a FIFO
    (or a device node: as root, -o /dev/null replaced /dev/null) became a
    regular file.  Now refused, exit 2, and the FIFO stays."""
    fifo = tmp_path / "x"
    os.mkfifo(fifo)
    r = run(*cheap(cmd, fifo), timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "-o" in r.stderr and "a FIFO, not a regular file" in r.stderr
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert leftovers(tmp_path) == ["x"]


def test_device_node_is_not_replaced(run, tmp_path):
    """Defect: as test_fifo_is_not_replaced, for a character device (made
    with mknod as root; the same node as /dev/null)."""
    dev = tmp_path / "null"
    try:
        os.mknod(dev, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    except PermissionError:
        pytest.skip("mknod needs root")
    r = run("trajectory", "--t-end", "1", "-q", "-o", dev)
    assert r.returncode == 2 and "a character device, not a regular file" in r.stderr
    assert stat.S_ISCHR(os.lstat(dev).st_mode)
    assert leftovers(tmp_path) == ["null"]


def test_symlink_is_written_through(run, tmp_path):
    """Defect: a symbolic link given to -o was replaced by a regular file
    (the link lost).  The contract (ss_io.h): the link is followed, like
    cp; its target is created (a dangling link) or replaced (a regular
    file), the link stays; a link to a FIFO is refused."""
    (tmp_path / "d").mkdir()
    link = tmp_path / "link.h5"
    os.symlink("d/target.h5", link)                # dangling: the target is created
    r = run("trajectory", "--t-end", "1", "-q", "-o", link)
    assert r.returncode == 0, r.stderr
    assert os.path.islink(link) and os.readlink(link) == "d/target.h5"
    with h5py.File(tmp_path / "d" / "target.h5") as f:
        assert text(f.attrs["kind"]) == "trajectory"
    (tmp_path / "d" / "target.h5").write_bytes(b"old")   # an existing target: replaced
    r = run("section", "--skip", "0", "--keep", "1", "--max-time", "10", "-q", "-o", link)
    assert r.returncode == 0, r.stderr
    assert os.path.islink(link)
    with h5py.File(tmp_path / "d" / "target.h5") as f:
        assert text(f.attrs["kind"]) == "section"
    os.mkfifo(tmp_path / "d" / "fifo")
    os.symlink("d/fifo", tmp_path / "tofifo")
    r = run("trajectory", "--t-end", "1", "-q", "-o", tmp_path / "tofifo")
    assert r.returncode == 2 and "a FIFO" in r.stderr
    assert stat.S_ISFIFO(os.lstat(tmp_path / "d" / "fifo").st_mode)
    assert leftovers(tmp_path) == ["d", "link.h5", "tofifo"]
    assert leftovers(tmp_path / "d") == ["fifo", "target.h5"]


def test_reproduce_refuses_a_fifo_in_its_directory_before_computing(run, tmp_path):
    """Defect: reproduce --out DIR renamed its files over whatever DIR held
    (and remove()d fig5_bifurcation.h5 whatever it was); now every name is
    checked first, so a FIFO fails at once instead of after the scenes."""
    out = tmp_path / "r"
    out.mkdir()
    os.mkfifo(out / "fig5_bifurcation.h5")
    r = run("reproduce", "--no-plots", "-q", "--out", out, timeout=60)
    assert r.returncode == 2, r.stderr
    assert "fig5_bifurcation.h5" in r.stderr and "a FIFO" in r.stderr
    assert leftovers(out) == ["fig5_bifurcation.h5"]
    r = run("reproduce", "--no-plots", "-q", "--out", "", timeout=60, cwd=tmp_path)
    assert r.returncode == 2 and "--out" in r.stderr


@pytest.mark.parametrize("cmd", WRITERS)
@pytest.mark.parametrize("kind", ["empty", "directory"])
def test_bad_output_name_refused_before_computing(run, tmp_path, cmd, kind):
    """Defect: -o '' and -o DIR ran the whole computation and only then
    failed (exit 4); the name is now checked first: exit 2 naming -o."""
    out = "" if kind == "empty" else tmp_path
    r = run(*cheap(cmd, out), timeout=60, cwd=tmp_path)   # the old code's ".partial" here
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "-o ''" in r.stderr if kind == "empty" else "is a directory" in r.stderr
    assert leftovers(tmp_path) == []


def test_longest_legal_name_is_written(run, tmp_path):
    """Defect: a 246-255 byte file name failed with "is its directory
    writable?" because the temporary name NAME.tmp-PID was too long; the
    temporary name is now shortened to fit, so a 255-byte name works, and a
    256-byte one is refused before computing, saying why."""
    name = "a" * (NAME_MAX - 3) + ".h5"
    r = run("trajectory", "--t-end", "1", "-q", "-o", tmp_path / name)
    assert r.returncode == 0, r.stderr
    assert leftovers(tmp_path) == [name]
    with h5py.File(tmp_path / name) as f:
        assert text(f.attrs["kind"]) == "trajectory"
    r = run("trajectory", "--t-end", "1", "-q", "-o", tmp_path / ("b" + name))
    assert r.returncode == 2, r.stderr
    assert "File name too long" in r.stderr and "256 bytes" in r.stderr
    assert leftovers(tmp_path) == [name]


def test_sweep_with_the_longest_name_journals_and_resumes(run, exe, tmp_path):
    """Defect: a sweep's -o whose journal NAME.partial (and its temporary
    NAME.partial.XXXXXX) is longer than 255 bytes failed with a bare
    "cannot create", so a legal -o could not be swept.  Now the journal's
    name is shortened with a digest of the whole name: the sweep runs, and
    an interrupted one resumes from that same journal."""
    name = "c" * (NAME_MAX - 3) + ".h5"
    r = run("bifurcation", "--n", "2", *BIF, "-o", tmp_path / name)
    assert r.returncode == 0, r.stderr
    assert leftovers(tmp_path) == [name]
    (tmp_path / name).unlink()
    args = [exe, "bifurcation", "--n", "40", "--skip", "200", "--keep", "3", "--threads", "1",
            "-q", "-o", str(tmp_path / name)]
    p = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    journal = []
    while time.monotonic() < deadline and p.poll() is None:
        journal = [f for f in tmp_path.iterdir() if f.name.endswith(".partial")]
        # a record is ~ 8 * 58 bytes; the header ~1.5 KiB: wait for a few
        if journal and journal[0].stat().st_size > 4000:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert len(journal) == 1 and "~" in journal[0].name, journal
    assert len(journal[0].name.encode()) <= NAME_MAX - 7   # room for .XXXXXX
    r = run(*[a for a in args[1:] if a != "-q"], "--resume")   # -q would hide the report
    m = re.search(r"resumed (\d+) of 40", r.stderr)
    assert r.returncode == 0 and m and int(m.group(1)) >= 1, r.stderr
    assert leftovers(tmp_path) == [name]


# ---- 5: fsync before the rename ----

def test_commit_fsyncs_file_then_directory(run, exe, tmp_path):
    """Defect: h5out_commit renamed without fsync, so a finished file might
    not survive a power loss.  Now: fsync of the temporary file, rename,
    fsync of the directory (strace -y shows each descriptor's path)."""
    if not shutil.which("strace"):
        pytest.skip("no strace")
    out = tmp_path / "t.h5"
    log = tmp_path.parent / (tmp_path.name + ".strace")
    p = subprocess.run(["strace", "-f", "-y", "-qq", "-o", str(log), "-e",
                        "trace=fsync,fdatasync,rename,renameat,renameat2", exe, "trajectory",
                        "--t-end", "1", "-q", "-o", str(out)], capture_output=True, text=True)
    if p.returncode != 0 and "ptrace" in p.stderr:
        pytest.skip("ptrace not permitted here")
    assert p.returncode == 0, p.stderr
    calls = [line.split(None, 1)[1] for line in log.read_text().splitlines()]
    log.unlink()
    i_file = next(i for i, c in enumerate(calls)
                  if c.startswith(("fsync(", "fdatasync(")) and ".tmp-" in c)
    i_ren = next(i for i, c in enumerate(calls) if c.startswith("rename") and ".tmp-" in c)
    i_dir = next(i for i, c in enumerate(calls) if c.startswith("fsync(")
                 and c.split("<", 1)[1].split(">", 1)[0] == str(tmp_path))
    assert i_file < i_ren < i_dir, calls


# ---- 6: whole numbers in exponent form ----

def test_integer_options_take_exponent_form(run, tmp_path):
    """Defect: --max-steps 1e7 was refused although --help shows the default
    as 1e7.  Exact integers in exponent form are taken; non-integers,
    hexadecimal and out-of-range values are refused with the usual message."""
    out = tmp_path / "o.h5"
    for good in ("1e7", "2.5e3", "1E3"):
        r = run("trajectory", "--t-end", "1", "--method", "rkck", "--max-steps", good, "-q",
                "-o", out)
        assert r.returncode == 0, (good, r.stderr)
        with h5py.File(out) as f:
            assert f.attrs["max_steps"] == int(float(good))
    for bad in ("1.5", "2.5e0", "0x10", "1e30", "1e", "nan", "inf", ""):
        r = run("trajectory", "--t-end", "1", "--max-steps", bad, "-q", "-o", out)
        assert r.returncode == 2, (bad, r.stderr)
        assert f"--max-steps: expected a whole number >= 1, got '{bad}'" in r.stderr
    r = run("bifurcation", "--n", "2e0", "--v0-min", "0.02", "--v0-max", "0.03", *BIF,
            "-o", out)
    assert r.returncode == 0, r.stderr


# ---- 7: fixed-point -q ----

def test_fixed_point_has_quiet(run, tmp_path):
    """Defect: fixed-point had no -q/--quiet, which every other command
    has.  -q leaves out the table on stdout; the file is still written."""
    out = tmp_path / "fp.h5"
    for q in ("-q", "--quiet"):
        r = run("fixed-point", "--v0", "0.05", q, "-o", out)
        assert r.returncode == 0, r.stderr
        assert r.stdout == ""
    with h5py.File(out) as f:
        assert f["/fixed_point/y"].shape == (8,)
    r = run("fixed-point", "--help")
    assert "-q, --quiet" in r.stdout


# ---- 8: conflicting options ----

@pytest.mark.parametrize("args, both", [
    (["bifurcation", "--n", "2", "--set", "v0=0.02", *BIF], ("--set v0", "--v0-min")),
    (["bifurcation", "--values", "0.02,0.03", "--n", "5", *BIF], ("--values", "--n")),
    (["bifurcation", "--values", "0.02,0.03", "--v0-max", "0.04", *BIF],
     ("--values", "--v0-max")),
    (["lyapunov-sweep", "--n", "2", "--v0", "0.02", *LSW], ("--v0", "--param")),
    (["lyapunov-sweep", "--param", "eps", "--from", "1e-4", "--to", "2e-4", "--n", "2",
      "--set", "eps=3e-4", *LSW], ("--set eps", "--param")),
    (["lyapunov-sweep", "--n", "2", "--param2", "eps", "--from2", "1e-4", "--to2", "2e-4",
      "--n2", "2", "--eps", "3e-4", *LSW], ("--eps", "--param2")),
])
def test_conflicting_options_refused(run, tmp_path, args, both):
    """Defect: an option that contradicts the sweep was silently ignored
    (--set v0 beside bifurcation's V0 sweep, --n beside --values, --v0 or
    --set P beside lyapunov-sweep's --param P).  Now exit 2 naming both."""
    r = run(*args, "-o", tmp_path / "o.h5", timeout=120)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert both[0] in r.stderr and both[1] in r.stderr, r.stderr
    assert leftovers(tmp_path) == []


# ---- 9: one rule for descending ranges ----

def test_descending_bifurcation(run, tmp_path):
    """Defect: bifurcation refused --v0-min > --v0-max while lyapunov-sweep
    took --from > --to.  A descending sweep (hysteresis with --start
    continue) now runs downwards, the file says so, and the plotting tool
    reads it."""
    out = tmp_path / "down.h5"
    r = run("bifurcation", "--v0-min", "0.03", "--v0-max", "0.02", "--n", "3", "--start",
            "continue", *BIF, "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        np.testing.assert_array_equal(f["/bifurcation/v0"][:], [0.03, 0.025, 0.02])
        assert text(f.attrs["sweep_direction"]) == "descending"
        assert (f.attrs["v0_min"], f.attrs["v0_max"]) == (0.02, 0.03)
        assert (f.attrs["v0_first"], f.attrs["v0_last"]) == (0.03, 0.02)
    from stickslip.plot import bifurcation as plot_bifurcation
    assert plot_bifurcation.main([str(out), "-o", str(tmp_path / "down.png")]) == 0
    assert (tmp_path / "down.png").stat().st_size > 0
    assert "downwards" in run("bifurcation", "--help").stdout


def test_descending_lyapunov_sweep_plots(run, tmp_path):
    """Defect: as test_descending_bifurcation, the lyapunov-sweep side: a
    descending line records from > to and plot_lyapmap reads it."""
    out = tmp_path / "down.h5"
    r = run("lyapunov-sweep", "--from", "0.03", "--to", "0.02", "--n", "2", *LSW, "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        g = f["/lyapunov_sweep"]
        np.testing.assert_array_equal(g["p1"][:], [0.03, 0.02])
        assert (g.attrs["p1_from"], g.attrs["p1_to"]) == (0.03, 0.02)
    from stickslip.plot import lyapmap as plot_lyapmap
    assert plot_lyapmap.main([str(out), "-o", str(tmp_path / "down.png")]) == 0
    assert "downwards" in run("lyapunov-sweep", "--help").stdout


@pytest.mark.parametrize("args, opt", [
    (["bifurcation", "--v0-min", "0.02", "--v0-max", "0.02", "--n", "3", *BIF], "--n"),
    (["lyapunov-sweep", "--from", "0.02", "--to", "0.02", "--n", "2", *LSW], "--n"),
    (["lyapunov-sweep", "--n", "1", "--from", "0.02", "--to", "0.02", "--param2", "eps",
      "--from2", "1e-4", "--to2", "1e-4", "--n2", "2", *LSW], "--n2"),
])
def test_equal_ends_need_one_value(run, tmp_path, args, opt):
    """Defect: an empty range with n > 1 (the same value n times) was taken
    by both sweeps; one rule now: equal ends only with n = 1."""
    r = run(*args, "-o", tmp_path / "o.h5", timeout=120)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert f"{opt}: " in r.stderr and "values need" in r.stderr
    assert leftovers(tmp_path) == []


# ---- 10: empty fields in lists ----

@pytest.mark.parametrize("opt, text, field", [
    ("--y0", "1,,2,3,4,5,6,7,8", 2),
    ("--y0", "0,0,0,0,0,0,0,0,", 9),
    ("--y0", ",0,0,0,0,0,0,0,0", 1),
    ("--values", "0.01,,0.02", 2),
    ("--values", "0.01,0.02,", 3),
])
def test_list_with_empty_field_refused(run, tmp_path, opt, text, field):
    """Defect: opts_double_list used strtok_r, which swallows empty fields:
    --y0 1,,2,3,4,5,6,7,8 and a trailing comma were taken (while --values
    refused the same list for its count).  One rule now: an empty field is
    refused, naming its position."""
    cmd = ["trajectory", "--t-end", "1", "-q"] if opt == "--y0" else ["bifurcation", *BIF]
    r = run(*cmd, opt, text, "-o", tmp_path / "o.h5")
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert f"{opt}: empty field {field} in '{text}'" in r.stderr
    assert leftovers(tmp_path) == []


# ---- a sweep point whose steps come slowly stops on SIGINT ----

def test_lyapunov_sweep_point_far_off_scale_stops_on_sigint(exe, tmp_path):
    """Defect (found by test_fuzz_cli.py at a 0.3 s timeout): lyapunov-sweep
    at V0 up to 2^31 - 1 hung after SIGINT: the point's attractor search ran
    its trajectory (rkck, tiny steps at that V0) to its first output time
    without a crossing, and only crossings and intervals polled the pool.
    Now every stepper of a point polls it every SS_STOP_POLL_STEPS steps
    (ss_stepper_config.stop): exit 130 within the 5 s the fuzz allows, the
    finished point kept in the journal, no final file.  The search now
    integrates by dopri5-exp, which gives up on that point at once (step
    size too small at t ~ 29: exit 3, the point named); the slow point is
    the time average by rkck with the search off (still running after 4 s
    without the signal, checked 2026-12-21)."""
    out = tmp_path / "out.h5"
    p = subprocess.Popen([exe, "lyapunov-sweep", "--n", "2", "--t-transient", "10",
                          "--t-total", "20", "--dt-ortho", "1", "--threads", "1", "-q",
                          "-o", str(out), "--to", "2147483647", "--attractor", "off",
                          "--method", "rkck"],
                         stderr=subprocess.PIPE, text=True)
    time.sleep(0.5 * (3 if under_asan(exe) else 1))   # the first point (V0 = 0.001) is done by then
    p.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    try:
        _, err = p.communicate(timeout=60)
    finally:
        p.kill()   # a hang must not outlive the test
    assert time.monotonic() - t0 < 5.0, err   # the fuzz harness's GRACE
    assert p.returncode == 130, err
    assert not out.exists(), leftovers(tmp_path)
