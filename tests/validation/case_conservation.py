"""Case 4: conservation in a closed box sloshing without viscosity: total
mass exact, momentum balance against gravity and wall forces, energy
drift; with the report's mirrored wall pressure, the conservative one and
the dynamic one, and a wall-free control."""

from __future__ import annotations

import numpy as np

from common import (G, Result, Section, UnstableError, VSCENES, World, finish,
                    plt)
from sph_bridge.binding import BOUNDARY

DYNAMIC = 2        # fluid.boundary_pressure = dynamic, as a number
# the paddle's runs: label (ending "(extra)": reported only), overrides
PADDLES = [
    ("0.2 m/s, conservative", []),
    ("0.5 m/s, conservative", ["obstacle.velocity=-0.5 0",
                               "obstacle.move_until=0.16"]),
    ("0.2 m/s, dynamic", ["fluid.boundary_pressure=dynamic"]),
    ("0.2 m/s, mirrored (extra)", ["fluid.boundary_pressure=mirrored"]),
    ("0.2 m/s, extrapolated (extra)", ["fluid.boundary_pressure="
                                       "extrapolated"]),
]


def internal_energy(rho, m, rho0, k):
    """sum m e(rho), e = int_rho0^rho p/s^2 ds for p = k(s/rho0 - 1) with
    negative pressure clamped: (k/rho0)(ln(rho/rho0) + rho0/rho - 1) above
    rho0, 0 below."""
    r = np.maximum(rho, rho0)
    return float(np.sum(m * (k / rho0) * (np.log(r / rho0) + rho0 / r - 1)))


def wall_energy(w, rho0, k):
    """The boundary particles' internal energy, sum rho0 V_b e(rho_b), with
    dynamic walls (their own density and pressure); 0 with the others,
    whose boundary particles have no state of their own."""
    if w.number("fluid.boundary_pressure") != DYNAMIC:
        return 0.0
    return internal_energy(w.densities(BOUNDARY), rho0 * w.volumes(BOUNDARY),
                           rho0, k)


def run(scene, overrides, threads, every=20):
    """Steps to the end (or to an instability); returns the figures, with
    W the work done on the fluid by the obstacles that move: -sum F.u dt,
    F the fluid's force on one in the state a step starts from and u its
    velocity then."""
    w = World(scene, overrides=overrides, threads=threads)
    t_end = w.number("simulation.end_time")
    rho0 = w.number("fluid.density")
    k = w.number("fluid.stiffness")
    g = -G if "collide" not in str(scene) else 0.0
    s0 = w.stats()
    M, m = s0.total_mass, s0.total_mass / w.fluid_count
    P0 = np.array(s0.momentum[:2])
    J = np.zeros(2)
    scale, worst_p, worst_m, work = 0.0, 0.0, 0.0, 0.0
    rec = {"t": [], "KE": [], "PE": [], "EI": [], "EW": [], "W": []}
    status = "ran to the end"

    def sample(s):
        rec["t"].append(s.time)
        rec["KE"].append(s.kinetic_energy)
        rec["PE"].append(s.potential_energy)
        rec["EW"].append(wall_energy(w, rho0, k))
        rec["EI"].append(internal_energy(w.densities(), m, rho0, k) +
                         rec["EW"][-1])
        rec["W"].append(work)

    sample(s0)
    try:
        while w.time < t_end * (1 - 1e-12):
            power = -sum(float(np.dot(w.body_force(b), w.body_velocity(b)))
                         for b in range(1, w.body_count))
            w.step()
            s = w.stats()
            work += power * s.dt
            J += s.dt * (np.array(s.wall_force[:2]) + M * np.array([0.0, g]))
            scale += s.dt * M * max(abs(g), 1.0)
            dP = np.array(s.momentum[:2]) - P0
            worst_p = max(worst_p, float(np.max(np.abs(dP - J))) / scale)
            worst_m = max(worst_m, abs(s.total_mass - M))
            if s.step % every == 0:
                sample(s)
    except UnstableError:
        status = f"unstable at t = {w.time:.2f} s"
    sample(w.stats())
    w.close()
    r = {key: np.array(v) for key, v in rec.items()}
    r["E"] = r["KE"] + r["PE"] + r["EI"]
    # energy that can move: kinetic plus potential above the lowest seen
    r["avail"] = r["KE"][0] + r["PE"][0] - r["PE"].min()
    r["EI_wall"] = r["EW"][-1] / r["avail"]   # the walls' share at the end
    r.update(worst_p=worst_p, worst_m=worst_m, status=status, t_end=t_end)
    return r


def case(out, quick: bool, threads: int = 0, extras: bool = False) -> Section:
    slosh = VSCENES / "slosh_2d.ini"
    end = ["simulation.end_time=1.0"] if quick else []
    cons = run(slosh, end, threads)
    mirr = run(slosh, ["fluid.boundary_pressure=mirrored",
                       "container.layers=2", "simulation.end_time=1.0"],
               threads)
    dyn = run(slosh, ["fluid.boundary_pressure=dynamic", *end], threads)
    extr = run(slosh, ["fluid.boundary_pressure=extrapolated",
                       "simulation.end_time=1.0"], threads)
    ctrl = run(VSCENES / "collide_periodic_2d.ini", [], threads)
    rel = {n: (r["E"][-1] - r["E"][0]) / r["avail"]
           for n, r in (("cons", cons), ("mirr", mirr), ("dyn", dyn),
                        ("extr", extr), ("ctrl", ctrl))}
    # a paddle pushing the water: its work against the energy change
    paddle = {}
    for label, extra in PADDLES:
        r = run(VSCENES / "paddle_2d.ini", extra, threads)
        gap = (r["E"] - r["E"][0]) - r["W"]
        paddle[label] = (r["W"][-1], gap[-1] / r["W"][-1],
                         float(np.max(np.abs(gap))) / r["W"][-1], r["status"])

    p = plt()
    # left: all four; right: without the mirrored wall, at its own scale
    fig, (ax, zoom) = p.subplots(1, 2, figsize=(10.4, 4))
    for r, label in [(cons, "closed box, conservative wall pressure"),
                     (mirr, "closed box, mirrored wall pressure (report)"),
                     (dyn, "closed box, dynamic wall pressure"),
                     (ctrl, "periodic, no walls (control)")]:
        line, = ax.plot(r["t"], (r["E"] - r["E"][0]) / r["avail"],
                        label=label)
        if r is not mirr:
            zoom.plot(r["t"], (r["E"] - r["E"][0]) / r["avail"],
                      color=line.get_color(), label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("(E - E0) / available energy")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Energy without viscosity")
    finish(fig, zoom, out / "conservation_energy.png",
           "the energy-consistent walls, closer", "time [s]",
           "(E - E0) / available energy", legend=False)

    results = [
        Result("conservation", "max |M(t) - M(0)| [kg]", cons["worst_m"],
               "== 0", cons["worst_m"] == 0.0),
        Result("conservation", "max |dP - impulse| / (M g t)",
               cons["worst_p"], "<= 1e-9", cons["worst_p"] <= 1e-9, "{:.2e}"),
        Result("conservation", "energy change / available, conservative",
               rel["cons"], "|.| <= 0.02", abs(rel["cons"]) <= 0.02,
               "{:+.4f}"),
        Result("conservation", "energy change / available, dynamic",
               rel["dyn"], "|.| <= 0.02", abs(rel["dyn"]) <= 0.02,
               "{:+.4f}"),
        Result("conservation", "energy change / available, mirrored (extra)",
               rel["mirr"], mirr["status"], None, "{:+.3f}"),
        Result("conservation", "energy change / available, extrapolated "
               "(extra)", rel["extr"], extr["status"], None, "{:+.3f}"),
        Result("conservation", "energy change / available, no walls (extra)",
               rel["ctrl"], "control", None, "{:+.4f}"),
        Result("conservation", "max |dP - impulse| / (M g t), mirrored",
               mirr["worst_p"], "<= 1e-9", mirr["worst_p"] <= 1e-9, "{:.2e}"),
    ]
    for label, (W, end_gap, worst_gap, status) in paddle.items():
        judged = label.endswith("(extra)") is False
        results.append(Result(
            "conservation", f"paddle {label}: max |dE - W| / W", worst_gap,
            ("<= 0.02" if judged else status) + f", W = {W:.3g} J/m",
            worst_gap <= 0.02 if judged else None, "{:.4f}"))
    paddle_text = "\n".join(
        f"| {label} | {v[0]:.4g} | {v[1] * 100:+.3f} % | {v[2] * 100:.3f} % "
        f"| {v[3]} |" for label, v in paddle.items())
    text = f"""`tests/validation/scenes/slosh_2d.ini`: a block 0.2 x 0.15 m thrown at
0.5 m/s into a closed 0.4 x 0.3 m box, no viscosity, {cons['t_end']:g} s.
The mass is the particle count times the particle mass and does not change.
The fluid's momentum changes only through gravity and the walls: the
symmetric pressure term (2.7) is antisymmetric pair by pair, so
P(t) - P(0) - sum dt (M g + F_wall) stays at rounding level (largest
{cons['worst_p']:.1e} of M g t; {mirr['worst_p']:.1e} with the mirrored
walls). The viscosity (2.8) is left out here because it weighs a pair by
m_j/rho_j: its pair forces are opposite only where rho_i = rho_j, so with
viscosity the balance holds to the density differences (8e-6 of M g t in
the 40 000-particle column of `test_validation_fast.py`), not to rounding.
Energy E = kinetic + potential + internal (sum m int p/rho^2 drho,
the energy of the clamped state equation) is compared with the energy
available at the start (kinetic plus potential above rest).

The report's mirrored wall pressure p_b = p_i (3.3) pushes with
2 p_i/rho_i^2, twice the force that follows from E through the boundary's
share of the density rho_i. The excess is not a gradient: as the fluid
beside a wall compresses and relaxes it pumps energy in. Without viscosity
the energy grows by {rel['mirr'] * 100:+.0f} % of the available energy
within 1 s ({mirr['status']}; splashes end up leaving through the walls).
`fluid.boundary_pressure = conservative` uses the single term: the energy
then changes by {rel['cons'] * 100:+.2f} % over {cons['t_end']:g} s. It is
a softer wall, so the scene uses 3 layers. `boundary_pressure = dynamic`
gives the boundary particles a state of their own (Crespo et al. 2007):
their summation density rho_b over fluid and walls, their pressure from
the state equation, and the pair term p_i/rho_i^2 + p_b/rho_b^2 of (2.7).
That is the force that follows from E with the boundary particles'
internal energy sum rho0 V_b e(rho_b) added, fixed particles doing no
work, so it keeps energy too: {rel['dyn'] * 100:+.2f} % over
{dyn['t_end']:g} s, counting that energy (it is {dyn['EI_wall'] * 100:.1f} % of the
available energy at the end). Unlike the conservative wall it is also
pressure-consistent beside the walls (case 2). The control, two blocks
colliding in a box periodic in x and y without walls, changes its energy by
{rel['ctrl'] * 100:+.2f} %: the fluid-fluid terms and the symplectic Euler
step keep energy. The extrapolated wall (`boundary_pressure =
extrapolated`, Adami et al. 2012) takes its pressure from the fluid's
around it, p_b ~ p_i beside the wall as the mirrored one, and no energy
of its own: it pumps energy in like the mirrored wall,
{rel['extr'] * 100:+.0f} % of the available energy within 1 s
({extr['status']}; mirrored {rel['mirr'] * 100:+.0f} %); it is for flows
with viscosity. The shipped scenes keep the report's mirrored pressure
(with their viscosity the pumping is damped), except the 1-million-particle
dam break: there, along a 2 m wall at low dissipation, the mirrored wall
made a 12 m/s jet within 0.02 s, so it uses the conservative wall.

A moving wall does work. In `tests/validation/scenes/paddle_2d.ini` a
plate 2 cm thick moves 8 cm to the left into water at rest in the same
box (no viscosity) and stops; the work it does on the fluid, W = -sum
F.u dt (F the fluid's force on it from `sph_world_body_force`, u its
velocity), must be the fluid's energy change dE (with the dynamic
walls' internal energy), over 1 s. Through the boundary's share of the
density a moving wall changes the internal energy at the rate the
pair forces' power against u gives, so the energy-consistent walls
keep the balance; the mirrored one, the control, adds its excess, and
so does the extrapolated one:

| paddle | W [J/m] | dE - W at the end, / W | largest gap dE - W, / W | run |
|---|---|---|---|---|
{paddle_text}
"""
    return Section("4. Conservation", results, text, ["conservation_energy.png"])
