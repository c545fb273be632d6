"""`stickslip basins` (issue 17, part 2): the command over the library's
ss_basins_run; the known answers of the analysis itself are C tests
(tests/analyses/test_basins.c: an analytic basin boundary, a known escape
rate, exact exponential quantiles).  Here:

- known answer from another command: at V0 = 0.05 every start of a slice
  around the steady sliding state settles on it (a stable focus: a
  1-crossing "cycle" at the equilibrium), and the attractor's point is
  `stickslip fixed-point`'s within tol / (1 - |mu|), mu = exp(Re lambda_1
  T) the contraction per return (T the attractor's period, lambda_1 the
  least stable eigenvalue): the settling test stops once successive
  returns are within tol, which leaves the point within that of its limit;
- 1 and 2 threads give the same file (every dataset but CPU times);
- bad input: exit 2, the message names the option and what it accepts, no
  file and no journal left;
- the layout: labels shaped nx x ny, the attractors' descriptions, the
  transients' statistics consistent with the labels;
- stickslip.load of a grid file and of a --random (transients) file gives
  the in-process stickslip.basins result, bitwise but CPU times, and its
  save() writes the file again;
- under MPI (a -Dmpi=enabled binary and mpirun, else skipped with the
  reason, as test_mpi_sweeps.py): 1 and 2 ranks of 1 and 2 threads give
  the plain run's file (every dataset and attribute but the run's own),
  and a rank interrupted mid-run is resumed to that file.
"""
import math

import h5py
import numpy as np
import pytest


BASE = ["--v0", "0.05", "--nx", "3", "--ny", "3", "--x-range", "0.04,0.06",
        "--y-range", "0.1,0.12", "-q"]


def test_equilibrium_basin_against_fixed_point(run, tmp_path):
    out, fp = tmp_path / "b.h5", tmp_path / "fp.h5"
    r = run("basins", *BASE, "--threads", "1", "-o", out)
    assert r.returncode == 0, r.stderr
    r = run("fixed-point", "--v0", "0.05", "-o", fp)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f, h5py.File(fp) as g:
        b = f["basins"]
        assert b["label"].shape == (3, 3)
        assert (b["label"][:] == 0).all()
        assert b.attrs["n_attractors"] == 1
        a = b["attractors"]
        assert a["crossings_per_period"][0] == 1
        point, y = a["point"][0], g["fixed_point/y"][:]
        re = g["fixed_point/eigenvalues_re"][:]
        mu = math.exp(max(re) * a["period"][0])     # the slowest contraction per return
        bound = b.attrs["tol"] / (1 - mu)           # relative max-norm, as the test's
        d = np.max(np.abs(point - y)) / np.max(np.abs(y))
        assert d <= bound, (d, bound)
        desc = [s.decode() if isinstance(s, bytes) else s
                for s in a["kind"].attrs["description"]]
        assert desc[0].startswith("0: cycle of 1 crossing"), desc
        t = f["transients"]
        assert t.attrs["n"] == 9 and t.attrs["n_settled"] == 9
        assert t.attrs["n_censored"] == 0
        lengths = t["lengths"][:]
        assert np.all(np.diff(lengths) >= 0)
        assert np.array_equal(np.sort(b["t_settle"][:].ravel()), lengths)
        # the settle times lie before the ends of the runs
        assert np.all(b["t_settle"][:] <= b["t_end"][:])


def test_threads_give_the_same_file(run, tmp_path):
    files = []
    for n in (1, 2):
        out = tmp_path / f"t{n}.h5"
        r = run("basins", *BASE, "--threads", n, "-o", out)
        assert r.returncode == 0, r.stderr
        files.append(out)
    with h5py.File(files[0]) as a, h5py.File(files[1]) as b:
        names = []
        a.visit(names.append)
        for name in names:
            if isinstance(a[name], h5py.Dataset) and "cpu" not in name:
                assert np.array_equal(a[name][()], b[name][()], equal_nan=True), name


def test_random_starts_are_seeded(run, tmp_path):
    """--random N: the same seed, the same starts; another seed, others;
    the starts lie in the box."""
    starts = []
    for seed in (3, 3, 4):
        out = tmp_path / f"r{seed}_{len(starts)}.h5"
        r = run("basins", "--v0", "0.05", "--random", "4", "--seed", seed, "--x-range",
                "0.04,0.06", "--y-range", "0.1,0.12", "-q", "--threads", "1", "-o", out)
        assert r.returncode == 0, r.stderr
        with h5py.File(out) as f:
            assert f["basins/label"].shape == (4, 1)
            x, y = f["basins/start_x"][:].ravel(), f["basins/start_y"][:].ravel()
            assert np.all((0.04 < x) & (x < 0.06)) and np.all((0.1 < y) & (y < 0.12))
            starts.append(np.concatenate([x, y]))
    assert np.array_equal(starts[0], starts[1])
    assert not np.array_equal(starts[0], starts[2])


@pytest.mark.parametrize("args, words", [
    (["--nx", "0"], ["--nx", "0"]),
    (["--nx", "100001"], ["--nx"]),
    (["--x-range", "0.05,-0.05"], ["--x-range", "A <= B"]),
    (["--y-range", "1"], ["--y-range"]),
    (["--x", "X2", "--y", "X2"], ["--y", "--x", "X2"]),
    (["--x", "Q"], ["--x", "X1", "V2"]),
    (["--tol", "1"], ["--tol", "(0, 1)"]),
    (["--match-tol", "0"], ["--match-tol"]),
    (["--confirm", "1"], ["--confirm", "2"]),
    (["--max-period", "1001"], ["--max-period", "1000"]),
    (["--random", "5", "--nx", "3"], ["--random", "--nx"]),
    (["--fit-from", "1e6"], ["--fit-from", "--max-time"]),
    (["--check-time", "-1"], ["--check-time"]),
    (["--var", "W"], ["--var"]),
    (["--method", "cvode-block"], ["--method"]),
])
def test_bad_input_refused(run, tmp_path, args, words):
    out = tmp_path / "bad.h5"
    r = run("basins", "--nx", "2", "--ny", "2", "-q", "-o", out, *args, cwd=tmp_path)
    assert r.returncode == 2, (args, r.returncode, r.stderr)
    assert r.stderr.startswith("stickslip basins: "), r.stderr
    for w in words:
        assert w in r.stderr, (args, w, r.stderr)
    assert list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())


def test_missing_output_refused(run, tmp_path):
    r = run("basins", "--nx", "2", "--ny", "2", cwd=tmp_path)
    assert r.returncode == 2 and "-o" in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []


def test_help_and_progress(run, tmp_path):
    r = run("basins", "--help")
    assert r.returncode == 0
    for opt in ("--x-range", "--random", "--seed", "--tol", "--confirm", "--match-tol",
                "--fit-from", "--threads", "--resume"):
        assert opt in r.stdout, opt
    out = tmp_path / "p.h5"
    r = run("basins", *[a for a in BASE if a != "-q"], "--threads", "1", "-o", out)
    assert r.returncode == 0, r.stderr
    assert "Transient lengths" in r.stdout and "label" in r.stdout
    assert "basins: 9 starts" in r.stderr      # the summary line on stderr


def test_python_basins_is_the_command(run, tmp_path):
    """stickslip.basins in-process: the command's labels, settle times and
    attractors, bitwise (the same library call on the same starts), and its
    save() writes the command's datasets."""
    stickslip = pytest.importorskip("stickslip")
    out = tmp_path / "cli.h5"
    r = run("basins", *BASE, "--threads", "1", "-o", out)
    assert r.returncode == 0, r.stderr
    b = stickslip.basins(stickslip.Model(v0=0.05), nx=3, ny=3, x_range=(0.04, 0.06),
                         y_range=(0.1, 0.12), threads=2)
    saved = tmp_path / "py.h5"
    b.save(saved)
    with h5py.File(out) as f, h5py.File(saved) as g:
        for name in ("label", "t_settle", "period", "t_end", "crossings", "y_end"):
            assert np.array_equal(f["basins"][name][()], b[name], equal_nan=True), name
            assert np.array_equal(f["basins"][name][()], g["basins"][name][()],
                                  equal_nan=True), name
        assert np.array_equal(f["basins/attractors/point"][0], b.attractors[0]["point"])
        assert np.array_equal(f["transients/lengths"][()], b.transients["lengths"])
        assert f["transients"].attrs["rate"] == b.transients["rate"]
    assert b.fractions == {0: 1.0}


def test_python_bad_input(tmp_path):
    stickslip = pytest.importorskip("stickslip")
    for kw, words in ((dict(x="X1", y="X1"), "y"), (dict(x_range=(1, 0)), "x_range"),
                      (dict(tol=2.0), "tol"), (dict(nx=0), "nx")):
        with pytest.raises(ValueError, match=words):
            stickslip.basins(nx=kw.pop("nx", 2), ny=2, max_time=10, **kw)


# the settings a basins file records, which load() must give back as the
# in-process call had them
SETTING_KEYS = ("x", "y", "x_range", "y_range", "nx", "ny", "random", "seed", "var",
                "direction", "max_time", "max_period", "tol", "confirm", "match_tol",
                "check_time", "method", "rtol", "atol", "max_steps")


def assert_loaded_is_computed(back, b):
    """load()'s Basins against the in-process one of the same starts: every
    per-start array bitwise but the CPU times (they differ run to run), the
    attractors and the transient statistics bitwise (doubles stored as
    doubles), the recorded settings equal."""
    assert type(back) is type(b) and (back.x, back.y) == (b.x, b.y)
    assert back.data.keys() == b.data.keys()
    for name in b.data:
        if name != "cpu_seconds":
            assert back.data[name].dtype == b.data[name].dtype, name
            assert np.array_equal(back.data[name], b.data[name], equal_nan=True), name
    assert back.data["cpu_seconds"].shape == b.data["cpu_seconds"].shape
    assert len(back.attractors) == len(b.attractors) >= 1
    for p, q in zip(back.attractors, b.attractors):
        assert p.keys() == q.keys()
        for k in q:
            assert np.array_equal(p[k], q[k]), k
    if b.transients is None:
        assert back.transients is None
    else:
        assert back.transients.keys() == b.transients.keys()
        for k in b.transients:
            assert np.array_equal(back.transients[k], b.transients[k], equal_nan=True), k
    for k in SETTING_KEYS:
        assert back.settings[k] == b.settings[k], (k, back.settings[k], b.settings[k])
    assert np.array_equal(back.settings["y0"], b.settings["y0"])
    assert back.model == b.model and back.fractions == b.fractions


def test_load_reads_a_grid_file(run, tmp_path):
    """stickslip.load of the command's grid file gives the Basins that
    stickslip.basins returns for the same starts.  Catches a dataset read
    into the wrong field (start_x vs the grid axis x), attractor kinds left
    as codes, a lost setting."""
    stickslip = pytest.importorskip("stickslip")
    out = tmp_path / "cli.h5"
    r = run("basins", *BASE, "--threads", "1", "-o", out)
    assert r.returncode == 0, r.stderr
    back = stickslip.load(out)
    b = stickslip.basins(stickslip.Model(v0=0.05), nx=3, ny=3, x_range=(0.04, 0.06),
                         y_range=(0.1, 0.12), threads=1)
    assert_loaded_is_computed(back, b)
    assert back.label.shape == (3, 3) and back.attrs["kind"] == "basins"
    assert back.settings["fit_from"] == b.transients["t_fit"]   # the fit's start as used
    assert "starts=(3, 3)" in repr(back)
    assert_resaved_is_the_file(back, out, tmp_path)


def assert_resaved_is_the_file(back, path, tmp_path):
    """load -> save writes the file again: every dataset and attribute
    bitwise but the call and the clock (api_compare's rule).  Catches a
    record field rebuilt from the wrong dataset, labels that come out
    otherwise from the rebuilt fingerprints, a setting save() reads that
    load() did not give back (threads, ranks, the fit's start, failures)."""
    from api_compare import file_differences
    again = tmp_path / f"again_{path.name}"
    back.save(again)
    # source_revision names the commit each side was built from: the same
    # for ./test.sh's binary and engine, not for a separate MPI build's binary
    bad = [d for d in file_differences(path, again) if d[:3] != ("attribute", "/",
                                                                    "source_revision")]
    assert bad == []


def test_load_reads_a_transients_file(run, tmp_path):
    """--random N (the transients mode), --fit-from given: load() gives the
    starts, the statistics and the fit's start of the file."""
    stickslip = pytest.importorskip("stickslip")
    out = tmp_path / "tr.h5"
    args = ["--v0", "0.05", "--random", "5", "--seed", "7", "--x-range", "0.04,0.06",
            "--y-range", "0.1,0.12", "--fit-from", "50", "--threads", "2", "-q"]
    r = run("basins", *args, "-o", out)
    assert r.returncode == 0, r.stderr
    back = stickslip.load(out)
    b = stickslip.basins(stickslip.Model(v0=0.05), random=5, seed=7, x_range=(0.04, 0.06),
                         y_range=(0.1, 0.12), fit_from=50, threads=1)
    assert_loaded_is_computed(back, b)
    assert back.label.shape == (5, 1) and back.settings["random"] == 5
    assert back.settings["fit_from"] == 50.0 and back.transients["t_fit"] == 50.0
    assert back.settings["threads"] == 2 and back.settings["ranks"] == 1
    assert_resaved_is_the_file(back, out, tmp_path)


def test_load_and_save_keep_the_labels_of_many_attractors(run, tmp_path):
    """A file whose labels depend on the fingerprints: with --tol 1e-3 the
    starts settle early, their fingerprints of the one focus spread by
    more than --match-tol 1e-6, and the classification splits it into
    several attractors, some of more than one start (measured: 7 from 9
    starts, one of 3) -- so a rebuilt fingerprint is not the start's own,
    and load -> save must still give the file back, labels included."""
    stickslip = pytest.importorskip("stickslip")
    out = tmp_path / "split.h5"
    r = run("basins", *BASE, "--tol", "1e-3", "--match-tol", "1e-6", "--threads", "2",
            "-o", out)
    assert r.returncode == 0, r.stderr
    back = stickslip.load(out)
    counts = [a["count"] for a in back.attractors]
    assert len(counts) >= 2 and max(counts) >= 2, counts   # the case described above
    assert_resaved_is_the_file(back, out, tmp_path)


# --- under MPI (a -Dmpi=enabled binary and mpirun, else skipped with the reason) ---

import signal  # noqa: E402

from test_mpi_sweeps import (MPI_ENV, mpirun, run_mpi,  # noqa: E402,F401 (the fixture)
                             start_and_hit_rank1)

# what differs between two runs of the same starts: the call, the clock, the
# CPU times and the ranks and threads themselves
RUN_ATTRS = {"/@command_line", "/@created_utc", "/@cpu_seconds", "/@ranks", "/@threads"}


def file_content(path):
    """Every dataset and attribute of a file by path ('group@attr' for an
    attribute), the run-dependent ones (RUN_ATTRS, CPU times) left out."""
    out = {}
    with h5py.File(path) as f:
        def visit(name, obj):
            for k in obj.attrs:
                out[f"/{name}@{k}"] = obj.attrs[k]
            if isinstance(obj, h5py.Dataset) and not name.endswith("cpu_seconds"):
                out["/" + name] = obj[()]
        for k in f.attrs:
            out[f"/@{k}"] = f.attrs[k]
        f.visititems(visit)
    return {k: v for k, v in out.items() if k not in RUN_ATTRS}


def assert_same_content(a, b):
    assert a.keys() == b.keys(), set(a) ^ set(b)
    for k in a:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        assert x.dtype == y.dtype and x.shape == y.shape, k
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), k


@pytest.mark.parametrize("starts", [["--nx", "3", "--ny", "4"],
                                    ["--random", "7", "--seed", "5"]], ids=["grid", "random"])
def test_one_and_two_ranks_give_the_same_file(exe, run, mpirun, tmp_path, starts):
    """`mpirun -n 1` and `mpirun -n 2` (1 and 2 threads a rank) against the
    plain binary: every dataset and attribute of the file identical but the
    call, the clock, the CPU times and the ranks/threads recorded.  Catches
    starts misplaced between ranks (a start's record stored at another's
    index), a start computed twice or never, labels in completion order,
    a rank with other settings."""
    args = ["basins", "--v0", "0.05", "--x-range", "0.04,0.06", "--y-range", "0.1,0.12",
            "--max-time", "2e4", "-q", *starts]
    ref = tmp_path / "ref.h5"
    r = run(*args, "--threads", "1", "-o", ref)
    assert r.returncode == 0, r.stderr
    want = file_content(ref)
    assert "/basins/label" in want and "/transients/lengths" in want   # the reader saw them
    for ranks, threads in ((1, 1), (2, 1), (2, 2)):
        out = tmp_path / f"mpi{ranks}x{threads}.h5"
        r = run_mpi(mpirun, exe, ranks, *args, "--threads", threads, "-o", out)
        assert r.returncode == 0, r.stderr
        assert_same_content(want, file_content(out))
        with h5py.File(out) as f:
            assert f.attrs["ranks"] == ranks and f.attrs["threads"] == threads
    stickslip = pytest.importorskip("stickslip")
    back = stickslip.load(out)     # 2 ranks of 2 threads: kept by load -> save
    assert back.settings["ranks"] == 2
    assert_resaved_is_the_file(back, out, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "again_mpi2x2.h5", "mpi1x1.h5", "mpi2x1.h5", "mpi2x2.h5", "ref.h5"]   # no journal


def test_interrupted_rank_and_resume_under_mpi(exe, run, mpirun, tmp_path):
    """SIGTERM to rank 1 while the starts are handed out: the job ends with
    exit 130 naming rank 1, the journal keeps the finished starts, no file;
    `mpirun -n 2 ... --resume` completes it to the plain run's file.
    Catches starts lost or redone across the interruption, a resume that
    disagrees with the MPI journal's settings."""
    # chaotic transients at V0 = 0.005 (~1e5 long): each start runs the whole
    # 2e4, ~0.3 s, so the job is still handing out starts when hit
    args = ["basins", "--v0", "0.005", "--nx", "6", "--ny", "5", "--max-time", "2e4", "-q"]
    ref = tmp_path / "ref.h5"
    r = run(*args, "--threads", "2", "-o", ref)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "cut.h5"
    code, err, secs = start_and_hit_rank1(mpirun, exe, args, out, signal.SIGTERM)
    assert code == 130, err
    assert "rank 1 (" in err and "interrupted" in err and "--resume" in err, err
    assert (tmp_path / "cut.h5.partial").exists() and not out.exists()
    r = run_mpi(mpirun, exe, 2, *args, "--threads", "1", "--resume", "-o", out)
    assert r.returncode == 0, r.stderr
    assert_same_content(file_content(ref), file_content(out))


def test_orbit_at_0_01712_is_period_1(run, tmp_path):
    """V0 = 0.01712: the stable period-1 orbit, whose slowest multipliers
    (-0.6619 +- 0.7465i, |mu| = 0.99763) turn 131.6 degrees a return, so a
    start spiralling in has its 11-returns within tol before its 1-returns
    (without the period check this start settled as an 11-crossing cycle of
    period 81.9893 at t = 22988).  Known answer: k = 1 and the continued
    orbit's period (data/basins/orbit_v0_0.02_to_0.01712.h5, Newton at rtol
    1e-11), within the period's error from section times located to the
    integrator's rtol 1e-9 over t ~ 3e4 (1e-9 * 3e4 / 7.45 ~ 4e-6 relative:
    bound 1e-5); and data/basins/basins_v0_0.01712.h5 (made by the command
    in docs/cli.md) lists the same attractor at k = 1."""
    root = __import__("pathlib").Path(__file__).resolve().parents[2]
    with h5py.File(root / "data/basins/orbit_v0_0.02_to_0.01712.h5") as f:
        assert float(f["continuation/v0"][-1]) == 0.01712
        T = float(f["continuation/period"][-1])
    out = tmp_path / "b.h5"
    r = run("basins", "--v0", "0.01712", "--y0", "0.0452339,-0.0534987,0.00639834,0.129322,0,"
            "-4.97e-06,-1.13e-06,0.00878796", "--nx", "1", "--ny", "1", "--x-range", "0.03,0.03",
            "--y-range", "0.09,0.09", "--threads", "1", "-q", "-o", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        b = f["basins"]
        assert b["crossings_per_period"][0, 0] == 1
        assert b["attractors/crossings_per_period"][0] == 1
        period = float(b["period"][0, 0])
    assert abs(period - T) <= 1e-5 * T, (period, T)
    with h5py.File(root / "data/basins/basins_v0_0.01712.h5") as f:
        a = f["basins/attractors"]
        assert list(a["crossings_per_period"][:]) == [1]
        assert abs(float(a["period"][0]) - period) <= 1e-5 * period
