"""options.replaced, the whole-file write of the bridge's tools (sweep,
render, bench, validate): a file appears complete or not at all."""

import errno
import os

import pytest

from sph_bridge import options


def test_replaced_keeps_old_file_on_failure(tmp_path):
    """A write that fails part way leaves the old file as it was and no
    .tmp, and its error names the file; one that succeeds replaces it."""
    path = tmp_path / "table.csv"
    path.write_text("old\n")
    with pytest.raises(OSError) as e:
        with options.replaced(path) as tmp:
            with open(tmp, "w") as f:
                f.write("half")
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    assert options.os_error(e.value) == \
        f"{path}: No space left on device"
    assert path.read_text() == "old\n"
    assert sorted(tmp_path.iterdir()) == [path]
    with options.replaced(path) as tmp:
        with open(tmp, "w") as f:
            f.write("new\n")
    assert path.read_text() == "new\n"
    assert sorted(tmp_path.iterdir()) == [path]


def test_sweep_plot_cut_short(hydro, tmp_path, python_run):
    """sweep under a file-size limit of 20 kB (RLIMIT_FSIZE): its CSV (6
    rows) fits and is whole; its plot (some 40 kB) does not, so it is
    absent, not a truncated PNG, and the last line names it, exit 1."""
    out = tmp_path / "sweep"
    r = python_run(["-m", "sph_bridge.sweep", hydro, "--key",
                    "fluid.viscosity", "--values", "1e-3,2e-3", "--steps",
                    "2", "--out", out], file_limit=20_000)
    png = out / "sweep_avg_density_error.png"
    assert r.returncode == 1
    # (matplotlib may first say it could not save its font cache)
    assert r.stderr.splitlines()[-1] == f"sweep: {png}: File too large"
    assert "Traceback" not in r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["sweep.csv"]
    rows = (out / "sweep.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 3            # header, steps 0-2 per value
