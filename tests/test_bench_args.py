"""The bench program's command line (csrc/bench/bench.c): a value it
cannot use is refused with a line naming the option and exit 2, before
it runs a case or writes its CSV (an unknown case had run nothing and
printed an empty table; --threads 0 or x had run the default). A failed
write or a Ctrl-C leaves no CSV cut short and no .tmp."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
BENCH = pathlib.Path(os.environ.get("SPH_BENCH", ROOT / "build" / "bench"))


@pytest.mark.parametrize("args, want", [
    (["--cases", "2d-1e4,nope"], "--cases: no case 'nope'; cases: 2d-1e4"),
    (["--threads", "0"], "--threads: expected a whole number from 1 to "
                         "4096, got '0'"),
    (["--threads", "1,x"], "--threads: expected a whole number from 1 to "
                           "4096, got 'x'"),
    (["--repeat", "16"], "--repeat: expected a whole number from 1 to 15, "
                         "got '16'"),
    (["--scale", "0"], "--scale: expected a factor > 0 and <= 1000, got '0'"),
    (["--bogus"], "usage: bench")])
def test_refused(tmp_path, args, want):
    csv = tmp_path / "bench.csv"
    r = subprocess.run([str(BENCH), "--csv", str(csv), *args],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert want in r.stderr and r.stdout == ""
    assert not csv.exists()


def test_unwritable_solver_csv_refused_before_running(tmp_path):
    """A --solver-csv path that cannot be written stops the bench before
    its first table runs (it had been opened only after that table)."""
    csv, solver = tmp_path / "bench.csv", tmp_path / "missing" / "s.csv"
    r = subprocess.run([str(BENCH), "--cases", "2d-1e4,dam-wcsph",
                        "--threads", "1", "--repeat", "1", "--scale", "0.01",
                        "--csv", str(csv), "--solver-csv", str(solver)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1
    assert f"{solver}: No such file or directory" in r.stderr
    assert r.stdout == "" and not csv.exists()


def test_csv_cut_short_is_not_left(tmp_path):
    """A CSV write that fails (a file-size limit, RLIMIT_FSIZE, of 64
    bytes: the header alone is 114) leaves no truncated CSV and no .tmp;
    the row is printed, the line names the CSV, exit 1 (the bench had
    left a CSV cut at 64 bytes and exited 1 without a word)."""
    import resource
    import signal

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)   # EFBIG, not a kill
        resource.setrlimit(resource.RLIMIT_FSIZE, (64, 64))
    csv = tmp_path / "bench.csv"
    r = subprocess.run([str(BENCH), "--cases", "2d-1e4", "--threads", "1",
                        "--repeat", "1", "--scale", "0.01", "--csv",
                        str(csv)], preexec_fn=limit, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 1
    assert r.stdout.splitlines()[2].startswith("2d-1e4    1")
    assert r.stderr == f"bench: {csv}: File too large\n"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("case, table, kept", [
    ("2d-1e6", "case ", []),                  # the phase table
    ("dam-wcsph", "time to solution", ["bench.csv"])])   # the solver table
def test_interrupt_leaves_no_partial_csv(tmp_path, case, table, kept):
    """SIGINT while a table runs stops the bench within a step: exit 130,
    a line saying so, that table's CSV not written and its .tmp removed;
    a table finished before stays (the bench had been killed by the
    signal, leaving PATH.tmp; a 2d-1e6 step takes ~0.3 s here, a
    dam-wcsph run ~10 s)."""
    import signal
    import time
    csv, solver = tmp_path / "bench.csv", tmp_path / "solvers.csv"
    p = subprocess.Popen([str(BENCH), "--cases", case, "--threads", "1",
                          "--repeat", "3", "--csv", str(csv),
                          "--solver-csv", str(solver)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    try:
        lines = []
        while not any(ln.startswith(table) for ln in lines):
            ln = p.stdout.readline()
            assert ln, "bench ended before its table started"
            lines.append(ln)
        time.sleep(0.5)                 # inside the first case's steps
        started = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert p.returncode == 130
    assert time.monotonic() - started < 30
    assert "bench: interrupted; no CSV written" in err
    assert sorted(f.name for f in tmp_path.iterdir()) == kept
