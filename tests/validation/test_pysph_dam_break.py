"""The PySPH comparison's own parts (tests/validation/pysph_dam_break.py),
without PySPH: its geometry and its front, which must measure PySPH's
particles as case 1 measures libsph's."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import pysph_dam_break as p  # noqa: E402


@pytest.mark.parametrize("res", [4, 10])
def test_geometry(res):
    """The column a x 2a on the lattice a spacing from the walls' first
    layer, and LAYERS of wall around the 6a x 4a tank, counted by hand."""
    dx = p.A / res
    fluid, walls = p.geometry(res)
    assert len(fluid) == 2 * res * res
    assert np.allclose(fluid.min(axis=0), [dx, dx])
    assert np.allclose(fluid.max(axis=0), [p.A, 2 * p.A])
    nw, nh, L = 6 * res, 4 * res, p.LAYERS
    assert len(walls) == (nw + 2 * L) * (nh + L) - nw * nh
    # the first layers on x = 0, y = 0 and x = 6a + dx: faces half a
    # spacing in, at dx/2, dx/2 and 6a + dx/2
    inner = walls[(walls[:, 0] > -dx / 2) & (walls[:, 1] > -dx / 2)]
    assert np.isclose(inner[:, 1].min(), 0.0)
    assert np.isclose(walls[walls[:, 1] > 0.5, 0].min(), -(L - 1) * dx)
    assert np.isclose(np.sort(np.unique(walls[walls[:, 1] > 0.5, 0]))[L],
                      6 * p.A + dx)
    # fluid and walls never nearer than a spacing
    d2 = ((fluid[:, None, :] - walls[None, :, :]) ** 2).sum(axis=2)
    assert np.isclose(np.sqrt(d2.min()), dx)


def test_front_from_the_walls_face():
    """At rest the front is the last column's centre, half a spacing in
    from the column's edge at a: Z = 1 - 1/(2 res), as libsph's column
    (centres at (i + 1/2) dx) gives; moved by 3 dx it is 3/res more; a
    lone particle ahead does not count; T = t sqrt(2 g / a)."""
    res = 10
    dx = p.A / res
    fluid, _ = p.geometry(res)
    moved = fluid + [3 * dx, 0]
    splash = np.vstack([moved, [[4 * p.A, dx]]])
    t = [0.0, 0.1, 0.2]
    T, Z = p.front_series(t, [fluid, moved, splash], res, 3)
    assert np.allclose(Z, [1 - 0.5 / res, 1 + 2.5 / res, 1 + 2.5 / res],
                       rtol=0, atol=1e-12)
    assert np.allclose(T, np.array(t) * np.sqrt(2 * p.G / p.A))


def test_sound_speed():
    """c0 = 10 sqrt(2 g 2a): 62.64 m/s at a = 1 m."""
    assert p.sound_speed() == pytest.approx(62.642, abs=1e-3)


@pytest.mark.parametrize("argv, key", [
    (["--res", "2,x", "--pysph-python", "py"], "--res"),
    (["--res", "2", "--pysph-python", "py"], "--res"),
    (["--res", "20"], "--pysph-python")])
def test_bad_arguments(argv, key, capsys):
    """Refused with exit 2 and a line naming the option, before any run."""
    with pytest.raises(SystemExit) as e:
        p.main(argv)
    assert e.value.code == 2
    assert f"pysph_dam_break: error: {key}" in capsys.readouterr().err


def test_outputs(tmp_path):
    """The CSV, markdown and plot of two runs against the experiment, the
    figures of case_dam_break.metrics: a front on the experiment's points
    has RMS 0 and the experiment's speed; one 10 % ahead RMS 0.1."""
    import case_dam_break as d
    Te, Ze = d.experiment()
    T = np.union1d(np.linspace(0, 3.5, 71), Te[Te < 3.5])
    Z = np.interp(T, Te, Ze)          # through every experimental point
    rows = [p.rows_of("libsph", 20, T, Z, Z, Te, Ze),
            p.rows_of("PySPH", 20, T, 1.1 * Z, Z, Te, Ze)]
    assert rows[0]["rms"] == pytest.approx(0, abs=1e-12)
    assert rows[0]["front_speed"] == pytest.approx(
        rows[0]["experiment_speed"], rel=0.02)
    assert rows[1]["rms"] == pytest.approx(0.1, abs=1e-9)
    assert rows[1]["rms_strict"] == pytest.approx(0, abs=1e-12)
    p.write_outputs(tmp_path, rows, {("libsph", 20): (T, Z),
                                     ("PySPH", 20): (T, 1.1 * Z)})
    lines = (tmp_path / "pysph_dam_break.csv").read_text().splitlines()
    assert lines[0].split(",")[:5] == ["code", "a_over_h", "front_speed",
                                       "experiment_speed", "rms"]
    assert [r.split(",")[0] for r in lines[1:]] == ["libsph", "PySPH"]
    md = (tmp_path / "pysph_dam_break.md").read_text()
    assert "| PySPH | 20 |" in md and "| 0.1000 |" in md
    assert (tmp_path / "pysph_dam_break.png").stat().st_size > 10000
    assert not list(tmp_path.glob("*.tmp"))


def test_reuse(tmp_path):
    """With reuse the fronts an earlier run left are measured and PySPH is
    not run (its Python here would fail); without, it is."""
    import subprocess
    res = 10
    fluid, _ = p.geometry(res)
    dx = p.A / res
    np.savez(tmp_path / "fronts.npz", t=np.array([0.0, 0.1]), x0=fluid,
             x1=fluid + [2 * dx, 0])
    T, Z, Zs = p.run_pysph("/bin/false", res, tmp_path, reuse=True)
    assert np.allclose(Z, [1 - 0.5 / res, 1 + 1.5 / res])
    assert np.all(Zs < Z)         # the stricter front lies behind it
    with pytest.raises(subprocess.CalledProcessError):
        p.run_pysph("/bin/false", res, tmp_path, reuse=False)


def test_report_reads_the_record(tmp_path):
    """Case 1's report reads the comparison's CSV as write_outputs wrote
    it (speed, RMS by code and a/h), says whether its libsph figure is the
    present run's, and says nothing without the file."""
    import case_dam_break as d
    Te, Ze = d.experiment()
    T = np.union1d(np.linspace(0, 3.5, 71), Te[Te < 3.5])
    Z = np.interp(T, Te, Ze)
    rows = [p.rows_of("libsph", 40, T, Z, Z, Te, Ze),
            p.rows_of("PySPH", 40, T, 1.1 * Z, Z, Te, Ze)]
    p.write_outputs(tmp_path, rows, {("libsph", 40): (T, Z),
                                     ("PySPH", 40): (T, 1.1 * Z)})
    rec = d.pysph_record(tmp_path / "pysph_dam_break.csv")
    assert sorted(rec) == [("PySPH", 40), ("libsph", 40)]
    assert rec[("PySPH", 40)][1] == pytest.approx(0.1, abs=1e-6)
    assert rec[("libsph", 40)][1] == pytest.approx(0, abs=1e-6)
    now = d.pysph_text(rec, 40, 0.0)
    assert "PySPH's RMS error was 0.100" in now and "libsph's 0.000" in now
    assert "is this run's (0.0000)" in now
    stale = d.pysph_text(rec, 40, 0.05)
    assert "0.0000, is not this run's 0.0500" in stale
    assert "rerunning" in stale
    assert d.pysph_record(tmp_path / "missing.csv") == {}
    assert d.pysph_text({}, 40, 0.0) == ""
