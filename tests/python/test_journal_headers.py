"""The sweep journal's settings header is the library's (ss_journal.h:
ss_sweep_journal_header, ss_lyap_sweep_journal_header,
ss_basins_journal_header), and a journal of the build before the move
resumes.

- Known answer: data/journal_headers_7befaf5.json holds the settings part of
  the header (after the build's lines) of the journals that the commands of
  main at 7befaf5 (their own settings_text, before the move) wrote for four
  sweeps -- bifurcation, a listed 1-D and a ranged 2-D lyapunov-sweep with a
  target, basins; each command here, interrupted as soon as its journal
  exists (the header is complete before the name is linked), has written the
  same text byte for byte, but for basins' one new line "period_check = 1"
  after "check_time": basins' records changed with the settling test's
  period check, so its older journals are refused (the first line that
  differs), the others' resume.  A header that drifted would refuse every
  journal of the build before it.
- With STICKSLIP_OLD_EXE (a binary of the build before, e.g. main's): its
  interrupted journals resume with this binary into the file an
  uninterrupted run of this binary writes (every dataset but CPU times),
  and its basins journal is refused naming period_check (exit 2, the
  journal kept).  Skipped without it (the old binary is not part of the
  build).
"""
import json
import os
import pathlib
import signal
import struct
import subprocess
import time

import h5py
import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
GOLDEN = json.loads((HERE / "data/journal_headers_7befaf5.json").read_text())
CASES = {
    "bifurcation": ["bifurcation", "--n", "4", "--skip", "2000", "--keep", "50", "--max-time",
                    "1e5", "--threads", "1"],
    "lyapunov-sweep": ["lyapunov-sweep", "--values", "0.002,0.03,0.04", "--t-transient", "1e4",
                       "--t-total", "1e5", "--threads", "1"],
    "lyapunov-sweep-2d": ["lyapunov-sweep", "--n", "3", "--from", "0.03", "--to", "0.05",
                          "--param2", "mu0", "--from2", "0.7", "--to2", "0.8", "--n2", "2",
                          "--t-transient", "1e4", "--t-total", "1e5", "--attractor", "off",
                          "--method", "rk4", "--target-stderr", "1e-3", "--threads", "1"],
    "basins": ["basins", "--v0", "0.005", "--nx", "2", "--ny", "2", "--max-time", "1e5",
               "--threads", "1"],
}


def header(journal):
    b = pathlib.Path(journal).read_bytes()
    n = struct.unpack("<Q", b[:8])[0]
    return b[8:8 + n].decode()


def settings(text):
    """The settings part: the lines after the build's (byte_order the last)."""
    lines = text.splitlines()
    i = next(n for n, line in enumerate(lines) if line.startswith("byte_order = "))
    return "\n".join(lines[i + 1:]) + "\n"


def interrupted(exe, args, out, records=0):
    """`exe args -q -o out` stopped by SIGINT once its journal holds
    `records` records (0: once it exists); the exit status."""
    j = pathlib.Path(str(out) + ".partial")
    p = subprocess.Popen([exe, *args, "-q", "-o", str(out)], stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while time.time() - t0 < 120 and p.poll() is None:
        if j.exists() and j.stat().st_size > 8:
            text = header(j) if records else ""
            if not records:
                break
            rec = int(text.rsplit("record = ", 1)[1].split()[0])
            if j.stat().st_size >= 8 + len(text.encode()) + 8 + records * rec:
                break
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    return p.returncode, err


@pytest.mark.parametrize("case", sorted(CASES))
def test_header_is_the_old_builds(exe, tmp_path, case):
    out = tmp_path / "x.h5"
    rc, err = interrupted(exe, CASES[case], out)
    assert rc == 130, err
    got = settings(header(str(out) + ".partial"))
    want = GOLDEN[case]
    if case == "basins":
        want = want.replace("check_time = 100\n", "check_time = 100\nperiod_check = 1\n")
    assert got == want


def datasets(path):
    out = {}
    with h5py.File(path) as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()])
                     if isinstance(o, h5py.Dataset) and "cpu" not in n else None)
    return out


OLD = os.environ.get("STICKSLIP_OLD_EXE")
SMALL = {
    "bifurcation": ["bifurcation", "--n", "6", "--skip", "200", "--keep", "50", "--max-time",
                    "3e4", "--threads", "1"],
    "lyapunov-sweep": ["lyapunov-sweep", "--values", "0.02,0.03,0.04,0.05", "--t-transient",
                       "100", "--t-total", "2000", "--threads", "1"],
}


@pytest.mark.skipif(not OLD, reason="STICKSLIP_OLD_EXE (a binary of the build before) not set")
@pytest.mark.parametrize("case", sorted(SMALL))
def test_old_journal_resumes(exe, tmp_path, case):
    a = SMALL[case]
    out, plain = tmp_path / "r.h5", tmp_path / "plain.h5"
    rc, err = interrupted(OLD, a, out, records=1)
    assert rc == 130, err
    r = subprocess.run([exe, *a, "--resume", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0 and "resumed 1 of" in r.stderr, r.stderr
    r = subprocess.run([exe, *a, "-q", "-o", str(plain)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    A, B = datasets(out), datasets(plain)
    assert A.keys() == B.keys()
    for n in A:
        assert np.array_equal(A[n], B[n], equal_nan=True), n


@pytest.mark.skipif(not OLD, reason="STICKSLIP_OLD_EXE (a binary of the build before) not set")
def test_old_basins_journal_refused(exe, tmp_path):
    out = tmp_path / "b.h5"
    rc, err = interrupted(OLD, CASES["basins"], out)
    assert rc == 130, err
    before = pathlib.Path(str(out) + ".partial").read_bytes()
    r = subprocess.run([exe, *CASES["basins"], "--resume", "-q", "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "period_check = 1" in r.stderr, r.stderr
    assert pathlib.Path(str(out) + ".partial").read_bytes() == before and not out.exists()
