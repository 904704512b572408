"""The fast form of validation cases 1 and 2 (and of others: Couette
flow, the paddle's work, the wave maker) that make test runs: coarse,
with loose but meaningful thresholds, so that a regression in the physics
fails CI. The full figures come from make validate."""

import numpy as np

import case_dam_break as dam
import case_hydrostatic as hyd
import case_poiseuille as flow


def test_experiment_rows():
    """Martin & Moyce's 25 points, first and last as in the data file,
    T and Z increasing; the header line is not a point (it had been read
    as a row of NaN)."""
    Te, Ze = dam.experiment()
    assert len(Te) == 25 and np.all(np.isfinite(Te)) and np.all(np.isfinite(Ze))
    assert (Te[0], Ze[0], Te[-1], Ze[-1]) == (0.41, 1.11, 9.31, 14.0)
    assert np.all(np.diff(Te) > 0) and np.all(np.diff(Ze) > 0)
    assert int(np.sum(Te <= 3.35)) == 15


def test_dam_break_coarse():
    """a/h = 20: the front keeps the experiment's speed within 10 % and its
    path within 15 % RMS; the fluid keeps 99 % of its area."""
    Te, Ze = dam.experiment()
    T, Z, w = dam.run(20)
    w.close()
    speed, espeed, rms, _ = dam.metrics(T, Z, Te, Ze)
    assert abs(speed / espeed - 1) <= 0.10, (speed, espeed)
    assert rms <= 0.15, rms
    assert np.all(np.diff(Z[T > 0.3]) >= -0.05)  # the front does not retreat
    assert dam.area_kept(20, 1.0) >= 0.99


def test_hydrostatic_short():
    """After 2 s the pressure rises with depth at rho0 g within 3 % and the
    walls carry the weight."""
    w = hyd.settle(1.1, 2.0)
    m = hyd.measure(w)
    w.close()
    assert abs(m["slope"] - 1) <= 0.03, m["slope"]
    assert abs(m["excess"] / m["excess_eos"] - 1) <= 0.05
    assert abs(m["wall"] - 1) <= 1e-3


def test_hydrostatic_wall_models():
    """Beside the side walls (within 3 spacings) the pressure's slope is
    rho0 g within 3 % with the dynamic wall, whose boundary particles
    carry the pressure they are compressed to, as with the mirrored one;
    the conservative wall, the control, pulls the fluid beside it together
    and reads 14 % steep there (case 2's text gives the sum)."""
    near = {}
    for wall in ("dynamic", "conservative"):
        w = hyd.settle(1.1, 2.0, extra=[f"fluid.boundary_pressure={wall}",
                                        "container.layers=3"])
        m = hyd.measure(w)
        w.close()
        near[wall] = m["slope_near"]
        if wall == "dynamic":
            assert abs(m["slope"] - 1) <= 0.03, m["slope"]
            assert abs(m["wall"] - 1) <= 1e-3
    assert abs(near["dynamic"] - 1) <= 0.03, near
    assert near["conservative"] >= 1.08, near  # the control


def test_tall_wall_energy():
    """The column beside the 2 m wall of dam_break_2d_1m.ini (narrowed to
    0.5 m, dx = 5 mm: 40 000 particles, to t = 0.03 s). With viscosity and
    the energy-consistent wall force the total energy (kinetic + potential
    + internal, as in case 4) can only fall: it never rises above its start
    by 1e-4 of the energy the collapse can release, 0.75 M g (the column
    2 m high, settled 0.5 m deep over the 2 m floor). The report's mirrored
    wall, the control, pumps energy in: at this size a jet forms along the
    wall (7.7 m/s at t = 0.024 s, against 1 m/s in the collapse), which
    made the shipped scene use an energy-consistent wall. The dynamic wall
    is one too, once its boundary particles' internal energy is counted."""
    import case_conservation as cons
    from common import G, SCENES
    scene = SCENES / "dam_break_2d_1m.ini"
    size = ["simulation.spacing=0.005", "simulation.end_time=0.03",
            "fluid_block.max=0.5 2", "container.max=2 2.5"]
    release = 0.75 * (1000 * 0.5 * 2) * G
    gain = {}
    for wall in ("conservative", "dynamic", "mirrored"):
        r = cons.run(scene, [*size, f"fluid.boundary_pressure={wall}"], 0,
                     every=10)
        assert r["status"] == "ran to the end"
        gain[wall] = (r["E"].max() - r["E"][0]) / release
    assert gain["conservative"] <= 1e-4, gain
    assert gain["dynamic"] <= 1e-4, gain    # with the walls' own energy
    assert gain["mirrored"] >= 1e-3, gain  # the control: the test can see it


def test_couette_coarse():
    """Couette flow under a moving lid (case 3) at L/20: the start-up
    follows the series within 2 % of the lid's speed, and the profile
    reaches U y/L within 1 % by t = 0.3 s (three decay times)."""
    from common import VSCENES
    dx = 5e-5                  # periodic length: 8 spacings, 4 cells
    top = flow.L + 3 * dx
    coarse = [f"simulation.spacing={dx}", f"container.max=4e-4 {top}",
              "fluid_block.max=4e-4 1e-3", f"obstacle.max=4e-4 {top}"]
    prof = flow.profiles_of(VSCENES / "couette_2d.ini", coarse,
                            times=[0.01, 0.03, 0.1, 0.3])
    err = flow.couette_errors(prof)
    assert max(err) <= 0.02, err
    assert err[-1] <= 0.01, err
    # the lid moved the fluid: the top layer near U, the bottom near 0
    t, y, u = prof[-1]
    assert u[y > 0.9 * flow.L].mean() > 0.9 * flow.U_LID


def test_paddle_work():
    """A paddle pushing water without viscosity (case 4): its work -sum
    F.u dt is the fluid's energy change within 2 % all along with the
    conservative wall; the mirrored wall, the control, pumps energy in
    on top of it until the run blows up."""
    import case_conservation as cons
    from common import VSCENES
    fast = ["obstacle.velocity=-0.5 0", "obstacle.move_until=0.16",
            "simulation.end_time=0.5"]
    gaps = {}
    for wall in ("conservative", "mirrored"):
        r = cons.run(VSCENES / "paddle_2d.ini",
                     [*fast, f"fluid.boundary_pressure={wall}"], 0)
        assert r["W"][-1] > 10.0            # J/m: the paddle did push
        gaps[wall] = np.max(np.abs(r["E"] - r["E"][0] - r["W"])) / r["W"][-1]
    assert gaps["conservative"] <= 0.02, gaps
    assert gaps["mirrored"] >= 0.1, gaps   # the control: the test sees it


def test_wave_maker():
    """A piston wave maker (case 7, its quick flume at 25 particles per
    depth): one depth from the plate the waves are Biesel's height within
    15 % and their wavenumber linear theory's within 10 %; over the
    settling before the plate starts, the control, the gauges read under
    15 % of that height at the plate's frequency (0.085 when written)."""
    import case_wave_maker as wave
    ts, gauges, eta = wave.run(0.01, wave.QUICK)
    m = wave.measure(ts, gauges, eta, wave.QUICK["window"])
    assert abs(m["near"] - 1) <= 0.15, m["near"]
    assert abs(m["k_ratio"] - 1) <= 0.10, m["k_ratio"]
    still = wave.measure(ts, gauges, eta, (-1.5, 0.0))
    assert np.max(still["ratio"]) < 0.15, still["ratio"]


def test_unknown_case_refused(tmp_path, capsys):
    """validate.py names a case it does not have (and lists those it has)
    before it runs or writes anything."""
    import pytest
    import validate
    with pytest.raises(SystemExit) as e:
        validate.main(["--cases", "report,dambreak", "--out",
                       str(tmp_path / "v")])
    assert e.value.code == 2
    assert "no case dambreak (cases: dam_break," in capsys.readouterr().err
    assert not (tmp_path / "v").exists()


def test_unwritable_out_refused(tmp_path, capsys):
    """An --out folder that cannot be made (below a file) is one line
    naming it and exit 1, before any case runs (it had been a traceback)."""
    import validate
    (tmp_path / "file").write_text("")
    out = tmp_path / "file" / "v"
    assert validate.main(["--cases", "report", "--out", str(out)]) == 1
    err = capsys.readouterr()
    assert err.err == f"validate: {out}: Not a directory\n"
    assert "report_ch5" not in err.out


def test_quick_with_extras_refused(tmp_path, capsys):
    """--extras runs at full resolution, so with --quick it is refused,
    exit 2, before anything runs or is written."""
    import pytest
    import validate
    with pytest.raises(SystemExit) as e:
        validate.main(["--quick", "--extras", "--out", str(tmp_path / "v")])
    assert e.value.code == 2
    assert "--extras: the extra runs are at full resolution" in \
        capsys.readouterr().err
    assert not (tmp_path / "v").exists()


def test_report_names_its_run(tmp_path, capsys):
    """The report's first lines say which run it is and, without
    --extras, how to add the extra runs (a quick conservation case)."""
    import validate
    out = tmp_path / "v"
    assert validate.main(["--quick", "--cases", "conservation",
                          "--out", str(out)]) == 0
    head = (out / "report.md").read_text().splitlines()[2]
    assert ", quick run, " in head and "`make validate QUICK=1`" in head
    assert "`make validate EXTRAS=1` adds them" in head
    assert "conservation" in capsys.readouterr().out


def test_richardson():
    """e(h) = 0.12 - 0.3 h^1.5 at h = 1/40, 1/80, 1/160 gives back 0.12 and
    the order 1.5 (also for a figure that falls, and for the ratio 3);
    differences that change sign or do not shrink give no limit."""
    for e0, c, p, ratio in ((0.12, -0.3, 1.5, 2.0), (0.05, 2.0, 1.0, 2.0),
                            (1.0, 0.5, 2.0, 3.0)):
        hs = [1 / 40, 1 / 40 / ratio, 1 / 40 / ratio ** 2]
        limit, order = dam.richardson(*(e0 + c * h ** p for h in hs), ratio)
        assert abs(limit - e0) <= 1e-12 and abs(order - p) <= 1e-9
    for figs in ((0.10, 0.11, 0.105), (0.10, 0.11, 0.13), (0.1, 0.1, 0.1)):
        assert all(np.isnan(dam.richardson(*figs)))
    # the committed PySPH record's libsph figures at a/h = 40, 80, 160, by
    # hand: d1 = 0.0126963, d2 = 0.00509, 0.117388 + d2^2 / (d1 - d2)
    limit, order = dam.richardson(0.0996017, 0.112298, 0.117388)
    assert abs(limit - 0.120794) <= 2e-6 and abs(order - 1.3186) <= 1e-3
