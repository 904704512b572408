"""The bridge's benchmark (sph_bridge.bench): its arguments are checked
before it runs, and a tiny run writes the CSV it promises."""

import csv

import pytest

from sph_bridge.bench import main


@pytest.mark.parametrize("option, value, want", [
    ("--sizes", "1e4,-5", "expected numbers > 0 separated by commas"),
    ("--sizes", "1e4,,1e5", "expected numbers > 0 separated by commas"),
    ("--repeat", "0", "expected a whole number >= 1"),
    ("--seconds", "nan", "expected a time >= 0 in s"),
    ("--csv", "{tmp}/missing/bench.csv",
     "cannot write '{tmp}/missing/bench.csv': No such file or directory"),
    ("--csv", "{tmp}", "cannot write '{tmp}': Is a directory"),
])
def test_refuses_bad_arguments(tmp_path, capsys, option, value, want):
    """A value out of range stops the bench before it builds a world (the
    median of --repeat 0 had raised StatisticsError; a --csv in a missing
    folder had failed after the whole run, its figures lost)."""
    value, want = (s.replace("{tmp}", str(tmp_path)) for s in (value, want))
    with pytest.raises(SystemExit) as e:
        main([option, value])
    assert e.value.code == 2
    err = capsys.readouterr()
    assert f"argument {option}: {want}" in err.err
    assert "particles" not in err.out   # no table was started
    assert list(tmp_path.iterdir()) == []


def test_tiny_run_writes_csv(tmp_path):
    """--sizes 100: the scene's block 1 x 2 m at spacing 1 / round(sqrt(50))
    = 1/7 m holds 7 x 14 = 98 particles, 24 bytes each in the cloud."""
    out = tmp_path / "bench.csv"
    assert main(["--sizes", "100", "--repeat", "1", "--seconds", "0",
                 "--csv", str(out)]) == 0
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1
    assert int(rows[0]["particles"]) == 98
    assert int(rows[0]["bytes"]) == 98 * 24
    assert float(rows[0]["msgs_per_s"]) > 0



#: The bench, with a file-size limit (RLIMIT_FSIZE) of 64 bytes set once
#: its runs are done (they write bags of their own).
LIMITED = """import resource, sys
import sph_bridge.bench as b
run = b.run
def limited(*args):
    row = run(*args)
    resource.setrlimit(resource.RLIMIT_FSIZE, (64, 64))
    return row
b.run = limited
sys.exit(b.main(sys.argv[1:]))
"""


def test_csv_cut_short(tmp_path, python_run):
    """A CSV whose header alone (131 bytes) exceeds the file-size
    limit: the table is printed, no truncated CSV is left, and the last
    line names it, exit 1 (it had been a traceback and a CSV cut at 64
    bytes)."""
    out = tmp_path / "bench.csv"
    r = python_run(["-c", LIMITED, "--sizes", "100", "--repeat", "1",
                    "--seconds", "0", "--csv", out])
    assert r.returncode == 1
    assert r.stdout.splitlines()[1].split()[0] == "98"
    assert r.stderr.splitlines()[-1] == f"bench: {out}: File too large"
    assert list(tmp_path.iterdir()) == []
