"""`stickslip lyapunov-sweep` and the MPI variants of the sweeps (issue 6).

Part 1 (always): `lyapunov-sweep` with threads -- its layout, the order of a
2-D map, a point against `stickslip lyapunov`, thread-count independence,
resume after SIGKILL, bad input, a solver failure, the map plots.
Part 2 (a -Dmpi=enabled binary and mpirun on PATH, else skipped with the
reason): `mpirun -n 2` gives exactly the single-process datasets; a rank
that is interrupted or killed ends the job with a message naming it, keeps
the finished values, and --resume under mpirun completes the sweep to the
single-process result; a usage error is reported once and ends the job.

What each test would catch is in its docstring.  The points are short
(T = 300 after 300: 0.02-0.1 s each), so the file takes ~30 s on 2 cores.
"""
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from test_sections import leftovers
from stickslip._h5.h5read import text  # stickslip writes fixed-length strings: bytes in h5py

# short spectra: the tests are about distribution and bookkeeping, not accuracy
SHORT = ["--t-transient", "300", "--t-total", "300", "-q"]
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1"}


def lsweep(run, tmp_path, name, *args, expect=0, threads=2):
    out = tmp_path / name
    r = run("lyapunov-sweep", *SHORT, "--threads", threads, *args, "-o", out)
    assert r.returncode == expect, r.stderr
    return out


def datasets(path, group):
    """Every dataset of the group but the timings, which differ run to run."""
    with h5py.File(path) as f:
        g = f[group]
        return {k: g[k][...] for k in g if k != "cpu_seconds"}


def assert_same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k], equal_nan=True), k


# --- part 1: lyapunov-sweep with threads -----------------------------------------

def test_help_states_the_quick_defaults_and_the_build(run):
    r = run("lyapunov-sweep", "--help")
    assert r.returncode == 0 and "Usage: stickslip lyapunov-sweep" in r.stdout
    assert "--t-total 5e3" in r.stdout and "--paper-method: the paper's" in r.stdout
    assert "dopri5-exp rtol 1e-8" in r.stdout and "--attractor auto" in r.stdout   # lyapunov's
    assert "This build: " in r.stdout
    assert "lyapunov-sweep" in run("--help").stdout


def test_line_layout_and_consistency(run, tmp_path):
    """A 1-D sweep: shapes, the values (ends exact), and the derived maps
    consistent with the stored spectra.  Catches record fields stored in the
    wrong dataset (lambda_max not the largest exponent, counts that do not
    follow the classification rule |lambda| <= zero band -> 0)."""
    out = lsweep(run, tmp_path, "l.h5", "--n", "5")
    with h5py.File(out) as f:
        g = f["lyapunov_sweep"]
        assert text(f.attrs["kind"]) == "lyapunov-sweep" and np.isnan(f.attrs["v0"])
        assert text(f.attrs["swept_parameter"]) == "v0" and text(g.attrs["p1_name"]) == "v0"
        assert np.array_equal(g["p1"][:], np.linspace(0.001, 0.05, 5))
        assert g["p1"][0] == 0.001 and g["p1"][-1] == 0.05
        ex, zb = g["exponents"][:], g["zero_band"][:]
        assert ex.shape == (5, 8) and g["lambda_max"].shape == (5,) and "p2" not in g
        assert list(g["status"][:]) == [0] * 5
        assert np.array_equal(g["lambda_max"][:], ex.max(axis=1))
        assert np.array_equal(g["n_positive"][:], np.sum(ex > zb, axis=1))
        assert np.array_equal(g["n_negative"][:], np.sum(ex < -zb, axis=1))
        assert np.all(g["n_positive"][:] + g["n_zero"][:] + g["n_negative"][:] == 8)
        # lambda_8 by the sum rule (the default --last trace): the sum is <tr J>
        assert np.allclose(ex.sum(axis=1), g["mean_divergence"][:], rtol=1e-12, atol=1e-12)
        assert g.attrs["t_total"] == 300 and text(g.attrs["last"]) == "trace"
    assert leftovers(tmp_path) == ["l.h5"]


def test_map_order_matches_lines(run, tmp_path):
    """A 2-D map's column j is the 1-D sweep with the second parameter fixed
    at p2[j] (--set), bitwise.  Catches the (i, j) -> point index swapped or
    the second parameter not applied."""
    m = lsweep(run, tmp_path, "m.h5", "--n", "3", "--param2", "mu0", "--from2", "0.7",
               "--to2", "0.9", "--n2", "2")
    mm = datasets(m, "lyapunov_sweep")
    assert mm["lambda_max"].shape == (3, 2) and mm["exponents"].shape == (3, 2, 8)
    assert np.array_equal(mm["p2"], [0.7, 0.9])
    for j, mu0 in enumerate(mm["p2"]):
        line = datasets(lsweep(run, tmp_path, f"l{j}.h5", "--n", "3", "--set",
                               f"mu0={mu0!r}"), "lyapunov_sweep")
        for k in ("exponents", "stderr", "n_positive", "y_end", "status"):
            assert np.array_equal(mm[k][:, j], line[k]), k
    # the two columns differ: mu0 does act
    assert not np.array_equal(mm["exponents"][:, 0], mm["exponents"][:, 1])


def test_a_point_equals_the_lyapunov_command(run, tmp_path):
    """Point i of the sweep is `stickslip lyapunov` at that value with the
    same settings, bitwise.  Catches a sweep whose spectrum settings differ
    from the command's (blocks, vectors, transient, method)."""
    sw = datasets(lsweep(run, tmp_path, "s.h5", "--n", "3", "--param", "eps", "--from",
                         "1e-4", "--to", "3e-4"), "lyapunov_sweep")
    eps = sw["p1"][1]
    one = tmp_path / "one.h5"
    r = run("lyapunov", "--method", "dopri5-exp", "--last", "trace", "--dt-ortho", "10",
            "--t-transient", "300", "--t-total", "300", "--eps", repr(eps), "-q", "-o", one)
    assert r.returncode == 0, r.stderr
    with h5py.File(one) as f:
        g = f["lyapunov"]
        assert np.array_equal(g["exponents"][:], sw["exponents"][1])
        assert np.array_equal(g["stderr"][:], sw["stderr"][1])
        assert np.array_equal(g["zero_band"][:], sw["zero_band"][1])
        assert np.array_equal(g["y_end"][:], sw["y_end"][1])


def test_threads_do_not_change_the_result(run, tmp_path):
    """Catches shared state between worker threads or results stored by
    completion order instead of by point index."""
    a = datasets(lsweep(run, tmp_path, "a.h5", "--n", "6", threads=1), "lyapunov_sweep")
    b = datasets(lsweep(run, tmp_path, "b.h5", "--n", "6", threads=3), "lyapunov_sweep")
    assert_same(a, b)


def wait_for_records(journal, count, proc, timeout=60):
    """Until the journal holds `count` records past its header (sizes: the
    first size seen is the header alone, records are all the same size)."""
    sizes = []
    deadline = time.time() + timeout
    while time.time() < deadline and proc.poll() is None:
        if journal.exists():
            s = journal.stat().st_size
            if not sizes or s != sizes[-1]:
                sizes.append(s)
            if len(sizes) > count:
                return True
        time.sleep(0.005)
    return False


LONG = ["lyapunov-sweep", "-q", "--t-transient", "1000", "--t-total", "1000", "--n", "16"]


def test_resume_after_kill_gives_the_uninterrupted_result(exe, run, tmp_path):
    """SIGKILL mid-sweep, then --resume: finished points are not redone and
    the file equals an uninterrupted run's.  Catches a journal record that
    loses or misplaces a field of the Lyapunov record."""
    full = tmp_path / "full.h5"
    assert run(*LONG, "--threads", "2", "-o", full).returncode == 0
    out, journal = tmp_path / "cut.h5", tmp_path / "cut.h5.partial"
    p = subprocess.Popen([exe, *LONG, "--threads", "1", "-o", str(out)],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wait_for_records(journal, 2, p)
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert journal.exists() and not out.exists()
    r = run(*LONG, "--threads", "2", "--resume", "-o", out)
    assert r.returncode == 0, r.stderr
    assert not journal.exists()
    assert_same(datasets(full, "lyapunov_sweep"), datasets(out, "lyapunov_sweep"))


BAD = [
    (["--param", "v3"], "--param: unknown parameter 'v3'"),
    (["--param", "mu0"], "--param mu0: give its range with --from and --to"),
    (["--param", "eps", "--from", "0", "--to", "1e-4"], "eps must be > 0 at both ends"),
    (["--param2", "v0"], "--param2 v0: give its range with --from2 and --to2"),
    # the library's check (ss_lyap_sweep_check), the options it is about named first
    (["--param2", "v0", "--from2", "0.01", "--to2", "0.02"],
     "--param, --param2: lyapunov sweep: the two parameters must differ (both v0)"),
    (["--n2", "4"], "they belong to --param2"),
    (["--n", "1"], "--n: 1 value needs --from = --to"),
    (["--t-total", "15"], "--t-total: expected a whole multiple of --dt-ortho = 10"),
    (["--last", "trace", "--exponents", "3"], "--last: trace needs all 8 exponents"),
    (["--method", "rk4", "--dt-ortho", "0.0015"], "--dt-ortho: with --method rk4"),
    (["--threads", "0"], "--threads: expected a whole number >= 1"),
]


@pytest.mark.parametrize("args,msg", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input(run, tmp_path, args, msg):
    r = run("lyapunov-sweep", *args, "-o", tmp_path / "x.h5")
    assert r.returncode == 2 and msg in r.stderr, r.stderr
    assert leftovers(tmp_path) == []


def test_solver_failure_is_recorded_and_exit_3(run, tmp_path):
    """--max-steps 50 makes the default stepper give up at every point: the
    file is still written, each point has a negative status, counts -1, NaN
    numbers and its message (time and state) in `failures`; exit 3."""
    out = lsweep(run, tmp_path, "f.h5", "--n", "2", "--max-steps", "50", "--attractor", "off",
                 expect=3)
    with h5py.File(out) as f:
        g = f["lyapunov_sweep"]
        assert list(g["status"][:]) == [-5, -5] and list(g["n_positive"][:]) == [-1, -1]
        assert np.all(np.isnan(g["lambda_max"][:]))
        failures = text(g.attrs["failures"])
        assert "max_steps = 50 steps taken" in failures and "v0 = 0.001" in failures
        assert "(SS_EMAXSTEPS)" in failures and "failed at t = " in failures


def test_map_plots(run, tmp_path):
    """The plot module draws a line and a map, and refuses other files with
    exit 2 naming the file."""
    from stickslip.plot import lyapmap as plot_lyapmap
    line = lsweep(run, tmp_path, "line.h5", "--n", "3")
    grid = lsweep(run, tmp_path, "grid.h5", "--n", "2", "--param2", "eps", "--from2",
                  "1e-4", "--to2", "2e-4", "--n2", "2")
    for h5 in (line, grid):
        assert plot_lyapmap.main([str(h5)]) == 0
        png = h5.with_suffix(".png")
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
    other = tmp_path / "b.h5"
    assert run("bifurcation", "-q", "--n", "1", "--v0-min", "0.01", "--v0-max", "0.01",
               "--skip", "0", "--keep", "1", "-o", other).returncode == 0
    r = subprocess.run([sys.executable, "-m", "stickslip.plot.lyapmap", str(other)],
                       capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(plot_lyapmap.__file__)
                            .rsplit("/stickslip/", 1)[0]})
    assert r.returncode == 2 and "not a `stickslip lyapunov-sweep` file" in r.stderr
    assert str(other) in r.stderr


# --- part 2: MPI -----------------------------------------------------------------

@pytest.fixture(scope="module")
def mpirun(run):
    if "This build: MPI" not in run("lyapunov-sweep", "--help").stdout:
        pytest.skip("this stickslip was built without MPI (meson setup -Dmpi=enabled)")
    path = shutil.which("mpirun") or shutil.which("mpiexec")
    if not path:
        pytest.skip("no mpirun or mpiexec on PATH (Debian: apt-get install openmpi-bin)")
    return path


def mpi_cmd(mpirun, exe, n, *args):
    return [mpirun, "-n", str(n), exe, *map(str, args)]


def run_mpi(mpirun, exe, n, *args, timeout=120):
    return subprocess.run(mpi_cmd(mpirun, exe, n, *args), capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, **MPI_ENV})


BIF = ["bifurcation", "-q", "--n", "10", "--v0-min", "0.005", "--v0-max", "0.05", "--skip",
       "100", "--keep", "10", "--method", "rkck"]
MAP = ["lyapunov-sweep", *SHORT, "--n", "5", "--param2", "eps", "--from2", "1e-4",
       "--to2", "2e-4", "--n2", "2"]


@pytest.mark.parametrize("cmd,group", [(BIF, "bifurcation"), (MAP, "lyapunov_sweep")],
                         ids=["bifurcation", "lyapunov-sweep"])
def test_two_ranks_give_the_single_process_datasets(exe, run, mpirun, tmp_path, cmd, group):
    """`mpirun -n 2` (1 and 2 threads a rank) against the plain binary:
    every dataset identical.  Catches records misplaced between ranks, a
    value computed twice or never, a rank with other settings."""
    ref = tmp_path / "ref.h5"
    assert run(*cmd, "-o", ref).returncode == 0
    for threads in (1, 2):
        out = tmp_path / f"mpi{threads}.h5"
        r = run_mpi(mpirun, exe, 2, *cmd, "--threads", threads, "-o", out)
        assert r.returncode == 0, r.stderr
        assert_same(datasets(ref, group), datasets(out, group))
        with h5py.File(out) as f:
            assert f.attrs["ranks"] == 2 and f.attrs["threads"] == threads
    assert sorted(leftovers(tmp_path)) == ["mpi1.h5", "mpi2.h5", "ref.h5"]


def rank_pids(mpirun_pid):
    """{rank: pid} of mpirun's children (Open MPI starts local ranks itself)."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                st = f.read()
            if int(st[st.rindex(")") + 2:].split()[1]) != mpirun_pid:
                continue
            with open(f"/proc/{d}/environ", "rb") as f:
                for e in f.read().split(b"\0"):
                    if e.startswith(b"OMPI_COMM_WORLD_RANK="):
                        out[int(e.split(b"=")[1])] = int(d)
        except (OSError, ValueError):
            pass
    return out


def start_and_hit_rank1(mpirun, exe, cmd, out, sig):
    """Start `mpirun -n 2 cmd`, wait until two values are journaled, send
    sig to rank 1; returns (returncode, stderr, seconds from the signal to
    the job's end)."""
    p = subprocess.Popen(mpi_cmd(mpirun, exe, 2, *cmd, "--threads", "1", "-o", out),
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                         env={**os.environ, **MPI_ENV})
    try:
        assert wait_for_records(out.with_name(out.name + ".partial"), 2, p), \
            "the sweep ended before two values were journaled"
        pids = rank_pids(p.pid)
        assert 1 in pids, f"rank 1 not found among mpirun's children: {pids}"
        os.kill(pids[1], sig)
        t0 = time.time()
        _, err = p.communicate(timeout=60)     # a hang fails here
        return p.returncode, err, time.time() - t0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


@pytest.fixture(scope="module")
def long_ref(run, tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    refs = {}
    for name, cmd in (("map", LONG), ("bif", BIF_LONG)):
        refs[name] = d / f"{name}.h5"
        r = run(*cmd, "--threads", "2", "-o", refs[name])
        assert r.returncode == 0, r.stderr
    return refs


BIF_LONG = ["bifurcation", "-q", "--n", "16", "--v0-min", "0.005", "--v0-max", "0.05",
            "--skip", "800", "--keep", "10", "--method", "rkck"]


def test_interrupted_rank_ends_the_job_and_resume_completes_it(exe, mpirun, long_ref,
                                                                tmp_path):
    """SIGTERM to rank 1 only (as a node's batch system may): the job ends
    at once with exit 130 and a message naming rank 1, the journal keeps
    what rank 0 received, no output file; `mpirun -n 2 ... --resume`
    finishes it to the single-process datasets.  Catches a master that
    waits forever for a rank that stopped, and work lost on the way."""
    out = tmp_path / "cut.h5"
    code, err, secs = start_and_hit_rank1(mpirun, exe, LONG, out, signal.SIGTERM)
    assert code == 130, err
    assert "rank 1 (" in err and "interrupted" in err and "--resume" in err, err
    assert secs < 15
    assert (tmp_path / "cut.h5.partial").exists() and not out.exists()
    r = run_mpi(mpirun, exe, 2, *LONG, "--threads", "1", "--resume", "-o", out)
    assert r.returncode == 0, r.stderr
    assert_same(datasets(long_ref["map"], "lyapunov_sweep"), datasets(out, "lyapunov_sweep"))


def test_killed_rank_ends_the_job_and_resume_completes_it(exe, mpirun, long_ref, tmp_path):
    """SIGKILL to rank 1 (a crash): mpirun ends the job, non-zero, saying
    which rank died; the journal keeps the finished values and a resume
    under mpirun gives the single-process datasets.  Catches a job that
    hangs on a dead rank, or a journal torn by the kill."""
    out = tmp_path / "cut.h5"
    code, err, secs = start_and_hit_rank1(mpirun, exe, BIF_LONG, out, signal.SIGKILL)
    assert code != 0 and "rank 1" in err, err
    assert secs < 30
    assert (tmp_path / "cut.h5.partial").exists() and not out.exists()
    r = run_mpi(mpirun, exe, 2, *BIF_LONG, "--threads", "1", "--resume", "-o", out)
    assert r.returncode == 0, r.stderr
    assert "resuming" not in r.stderr      # -q
    assert_same(datasets(long_ref["bif"], "bifurcation"), datasets(out, "bifurcation"))


def test_usage_errors_end_the_job_once(exe, mpirun, tmp_path):
    """Every rank parses the options; only rank 0 speaks, and all end with
    exit 2 (no rank left waiting).  Same for a journal in the way, which
    only rank 0 sees."""
    r = run_mpi(mpirun, exe, 2, "lyapunov-sweep", "--t-total", "7", "-o", tmp_path / "x.h5",
                timeout=30)
    assert r.returncode == 2 and r.stderr.count("--t-total: expected a whole multiple") == 1
    (tmp_path / "j.h5.partial").write_bytes(b"")
    r = run_mpi(mpirun, exe, 2, *BIF, "-o", tmp_path / "j.h5", timeout=30)
    assert r.returncode == 2 and r.stderr.count("add --resume") == 1, r.stderr
    r = run_mpi(mpirun, exe, 2, *BIF, "--start", "continue", "-o", tmp_path / "c.h5",
                timeout=30)
    assert r.returncode == 2 and "--start continue: a sequential chain" in r.stderr
    assert leftovers(tmp_path) == ["j.h5.partial"]
