"""The sweep tool (sph_bridge.sweep): one run per value of a key, the CSV
of every row's statistics, and the overlay plot; with obstacles, the
force on each of them as further columns."""

import csv

import numpy as np
import pytest

from sph_bridge.binding import World
from sph_bridge.sweep import COLUMNS, main, sweep


def test_obstacle_force_columns(slab_tank, tmp_path):
    """The slab's force and torque columns hold World.body_wrench of each
    row's state, and --column plots one of them."""
    values = ["1e-3", "1e-2"]
    results, files = sweep(slab_tank, "fluid.viscosity", values,
                           column="obstacle_1_force_y", steps=40, every=20,
                           out=tmp_path)
    csv_path, png = files
    assert png.name == "sweep_obstacle_1_force_y.png" and png.stat().st_size
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0])[2:] == COLUMNS + [
        "obstacle_1_force_x", "obstacle_1_force_y", "obstacle_1_force_z",
        "obstacle_1_torque_x", "obstacle_1_torque_y", "obstacle_1_torque_z"]
    assert len(rows) == 2 * 3                # steps 0, 20, 40 per value
    for v in values:
        with World(slab_tank, overrides=[f"fluid.viscosity={v}"]) as w:
            w.step(40)
            f, t = w.body_wrench(1)
        last = [r for r in rows if r["fluid.viscosity"] == v][-1]
        assert int(last["step"]) == 40
        for q, want in (("force", f), ("torque", t)):
            np.testing.assert_allclose(
                [float(last[f"obstacle_1_{q}_{a}"]) for a in "xyz"], want,
                rtol=1e-15, atol=0)
        assert f[1] < 0                      # the water presses it down


def test_unknown_column_refused_before_running(slab_tank, tmp_path, capsys):
    out = tmp_path / "never"
    with pytest.raises(ValueError, match="obstacle_1_force_x"):
        sweep(slab_tank, "fluid.viscosity", ["1e-3"],
              column="obstacle_2_force_x", steps=5, out=out)
    assert not out.exists()
    assert main([str(slab_tank), "--key", "fluid.viscosity", "--values",
                 "1e-3", "--column", "speed", "--steps", "5", "--out",
                 str(out)]) == 2
    assert "'speed' is not one of" in capsys.readouterr().err
    assert not out.exists()
    # counts out of range (record's test has the others)
    with pytest.raises(SystemExit):
        main([str(slab_tank), "--key", "fluid.viscosity", "--values", "1e-3",
              "--every", "0", "--out", str(out)])
    assert "argument --every: expected a whole number >= 1, got '0'" in \
        capsys.readouterr().err
    with pytest.raises(ValueError, match="every: expected >= 1"):
        sweep(slab_tank, "fluid.viscosity", ["1e-3"], steps=5, every=0,
              out=out)
    assert not out.exists()


def test_unwritable_out_refused_before_running(slab_tank, tmp_path, capsys):
    """An --out folder that cannot be made (below a file) is one line
    naming it and exit 1, before any run (it had ended in a traceback)."""
    (tmp_path / "file").write_text("")
    out = tmp_path / "file" / "sweep"
    assert main([str(slab_tank), "--key", "fluid.viscosity", "--values",
                 "1e-3", "--steps", "5", "--out", str(out)]) == 1
    err = capsys.readouterr()
    assert err.err == f"sweep: {out}: Not a directory\n" and err.out == ""
