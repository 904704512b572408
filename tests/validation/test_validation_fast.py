"""The fast form of validation cases 1 and 2 that make test runs: coarse,
with loose but meaningful thresholds, so that a regression in the physics
fails CI. The full figures come from make validate."""

import numpy as np

import case_dam_break as dam
import case_hydrostatic as hyd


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
