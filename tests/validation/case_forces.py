"""Case 6: forces on solids (sph_world_body_force). Two settled tanks
whose forces follow from hydrostatics by hand: Archimedes' lift rho0 g A
on a box held under water (tests/validation/scenes/buoyancy_2d.ini), and
the push rho0 g H^2 / 2 of water of depth H on a dam plate, applied at
H/3 above the floor (dam_plate_2d.ini), at three spacings; and a box
free to float (scenes/floating_box_2d.ini, obstacle.density), whose
draft at rest is Archimedes' rho_b h_b / rho0.

The fluid is weakly compressible, p = k (rho/rho0 - 1), and the figures
are compared with the hand values for it, to first order in
eps = rho0 g H / k (0.0074 for the plate's 0.15 m at k = 2e5 Pa): the
pressure is p(d) = k (exp(rho0 g d / k) - 1) at depth d, the column
sinks to H (1 - eps/2) for its mass, so the push is
rho0 g H^2 / 2 (1 - 2 eps / 3) at H/3 (1 - 7 eps / 12) above the floor,
and the box, in water compressed by p_c / k at its centre, is lifted by
rho0 g A (1 + p_c / k)."""

from __future__ import annotations

import numpy as np

from common import G, SCENES, VSCENES, Result, Section, World, finish, plt

SPACINGS = (0.01, 0.005, 0.0025)
SPACINGS_QUICK = (0.01, 0.005)
BOX_AREA = 0.08 * 0.06        # m^2, buoyancy_2d.ini's obstacle
BOX_DEPTH = 0.25 - 0.11       # m, its centre below the water at rest
PLATE_FOOT = (0.1, 0.0)       # m, the wetted face's foot in dam_plate_2d.ini
WIDTH = 0.1                   # m, the water's width beside the plate


def settled(scene: str, dx: float, threads: int, extra=()):
    w = World(VSCENES / scene, overrides=[f"simulation.spacing={dx}",
                                          *extra], threads=threads)
    w.run_until(w.number("simulation.end_time"))
    return w


def buoyancy(dx: float, threads: int, extra=()) -> dict:
    """The box's lift over rho0 g A (1 + p_c / k), and its sideways force
    over it."""
    w = settled("buoyancy_2d.ini", dx, threads, extra)
    rho0, k = w.number("fluid.density"), w.number("fluid.stiffness")
    f = w.body_force(1)
    w.close()
    lift = rho0 * G * BOX_AREA * (1 + rho0 * G * BOX_DEPTH / k)
    return dict(ratio=f[1] / lift, side=abs(f[0]) / lift)


def plate(dx: float, threads: int, extra=()) -> dict:
    """The plate's push over rho0 g H^2 / 2 (1 - 2 eps/3) and its centre
    of pressure over H/3 (1 - 7 eps/12), H the depth the water's mass has
    at rho0; the moment about the foot q is the torque about the origin
    minus q x F."""
    w = settled("dam_plate_2d.ini", dx, threads, extra)
    rho0, k = w.number("fluid.density"), w.number("fluid.stiffness")
    H = w.stats().total_mass / (rho0 * WIDTH)
    eps = rho0 * G * H / k
    f, t = w.body_wrench(1)
    w.close()
    foot = t[2] - (PLATE_FOOT[0] * f[1] - PLATE_FOOT[1] * f[0])
    return dict(ratio=f[0] / (rho0 * G * H * H / 2 * (1 - 2 * eps / 3)),
                centre=(-foot / f[0]) / (H / 3 * (1 - 7 * eps / 12)), H=H,
                eps=eps)


CHANNEL = 0.05                # m, dam_plate_3d.ini's width (z)
FLOAT_BOX = (0.1, 0.06, 500.0)  # m, m, kg/m^3: floating_box_2d.ini's box
TANK_WIDTH = 0.4              # m, its tank
WATER = 0.15                  # m, its water's depth at the start
FLOAT_SPACINGS = (0.01, 0.005)  # judged at the last, quick run or full


def floating(dx: float, threads: int) -> dict:
    """scenes/floating_box_2d.ini at spacing dx: the mean height of the
    box's foot over t = 1.5 to 2.5 s (sampled every 0.01 s; the heave
    rings for seconds), against Archimedes by hand. The water fills
    n dx^2 of the lattice at rho0 (n its particles, those inside the box
    left out), compressed on average by rho0 g H / (2 k); with the area
    the box displaces at its draft s = rho_b h_b / rho0 the level is
    H = (n dx^2 (1 - rho0 g H0 / (2 k)) + w_b s) / L, and the foot rests
    at H - s. Figure: the draft below that level over s."""
    w = World(SCENES / "floating_box_2d.ini",
              overrides=[f"simulation.spacing={dx}"], threads=threads)
    rho0, k = w.number("fluid.density"), w.number("fluid.stiffness")
    width, height, rho_b = FLOAT_BOX
    n = w.fluid_count
    feet = []
    for t in np.arange(1.5, 2.5 + 1e-9, 0.01):
        w.run_until(t)
        feet.append(0.13 + w.body_displacement(1)[1])
    w.close()
    s = rho_b * height / rho0
    level = (n * dx * dx * (1 - rho0 * G * WATER / (2 * k)) +
             width * s) / TANK_WIDTH
    foot = float(np.mean(feet))
    return dict(ratio=(level - foot) / s, foot=foot, hand=level - s,
                swing=float(np.max(feet) - np.min(feet)), n=n)


def plate_3d(threads: int) -> dict:
    """dam_plate_3d.ini at 5 mm: the push over rho0 g H^2 / 2 (1 - 2 eps/3)
    times the channel's width, the centre of pressure's height over
    H/3 (1 - 7 eps/12) (the moment about the foot's line, along z) and
    its place across the channel over the middle, W/2 (the moment about
    y: z F_x)."""
    w = World(VSCENES / "dam_plate_3d.ini", threads=threads)
    w.run_until(w.number("simulation.end_time"))
    rho0, k = w.number("fluid.density"), w.number("fluid.stiffness")
    H = w.stats().total_mass / (rho0 * WIDTH * CHANNEL)
    eps = rho0 * G * H / k
    f, t = w.body_wrench(1)
    n = w.fluid_count
    w.close()
    foot = t[2] - (PLATE_FOOT[0] * f[1] - PLATE_FOOT[1] * f[0])
    return dict(ratio=f[0] / (rho0 * G * H * H / 2 * CHANNEL *
                              (1 - 2 * eps / 3)),
                centre=(-foot / f[0]) / (H / 3 * (1 - 7 * eps / 12)),
                across=(t[1] / f[0]) / (CHANNEL / 2), n=n)


def case(out, quick: bool, threads: int = 0, extras: bool = False) -> Section:
    spacings = SPACINGS_QUICK if quick else SPACINGS
    box = {dx: buoyancy(dx, threads) for dx in spacings}
    dam = {dx: plate(dx, threads) for dx in spacings}
    # the floating box: 10 and 5 mm (judged, 12 s), 2.5 mm with the
    # extras (74 s), which keeps make validate inside its 30 minutes
    fspacings = FLOAT_SPACINGS + ((0.0025,) if extras else ())
    flt = {dx: floating(dx, threads) for dx in fspacings}
    dam3 = plate_3d(threads) if extras else None
    fine = spacings[-1]
    box11 = buoyancy(fine, threads, ["simulation.smoothing_ratio=1.1"])
    dam11 = plate(fine, threads, ["simulation.smoothing_ratio=1.1"])

    p = plt()
    fig, ax = p.subplots(figsize=(5.2, 4))
    mm = np.array(spacings) * 1e3
    ax.plot(mm, [box[d]["ratio"] for d in spacings], "o-",
            label="box under water: lift / hand")
    ax.plot(mm, [dam[d]["ratio"] for d in spacings], "s-",
            label="dam plate: push / hand")
    ax.plot(mm, [dam[d]["centre"] for d in spacings], "^-",
            label="dam plate: centre of pressure / hand")
    ax.plot(np.array(fspacings) * 1e3, [flt[d]["ratio"] for d in fspacings],
            "v-", label="floating box: draft / hand")
    ax.axhspan(0.98, 1.02, color="k", alpha=0.08, label="1 +- 2 %")
    ax.set_xscale("log")
    ax.set_xticks(mm, [f"{m:g}" for m in mm])
    ax.minorticks_off()
    ax.invert_xaxis()
    finish(fig, ax, out / "forces_convergence.png",
           "Forces on solids, settled tanks (h = dx)", "spacing dx [mm]",
           "simulated / by hand")

    # judged at 2.5 mm, the full run's finest spacing: the forces integrate
    # case 2's pressure, so its 2 % holds them; the quick run's finest
    # (5 mm, 16 x 12 particles in the box) is reported only
    judged = not quick
    results = []
    for dx in spacings:
        last = dx == fine
        tag = "" if last and judged else " (extra)"
        ok = (lambda v: abs(v - 1) <= 0.02) if last and judged else \
            (lambda v: None)
        results += [
            Result("forces", f"box lift / rho_c g A, {dx * 1e3:g} mm"
                   + tag, box[dx]["ratio"], "1 +- 2 %" if tag == ""
                   else "convergence", ok(box[dx]["ratio"])),
            Result("forces", f"plate push / hand, "
                   f"{dx * 1e3:g} mm" + tag, dam[dx]["ratio"],
                   "1 +- 2 %" if tag == "" else "convergence",
                   ok(dam[dx]["ratio"])),
            Result("forces", f"plate pressure centre / hand, "
                   f"{dx * 1e3:g} mm" + tag, dam[dx]["centre"],
                   "1 +- 2 %" if tag == "" else "convergence",
                   ok(dam[dx]["centre"])),
        ]
    for dx in fspacings:
        judge = dx == FLOAT_SPACINGS[-1]
        results.append(Result(
            "forces", f"floating box draft / hand, {dx * 1e3:g} mm"
            + ("" if judge else " (extra)"), flt[dx]["ratio"],
            "1 +- 2 %" if judge else "convergence",
            abs(flt[dx]["ratio"] - 1) <= 0.02 if judge else None))
    results += [
        Result("forces", f"box lift / rho_c g A, h = 1.1 dx, "
               f"{fine * 1e3:g} mm (extra)", box11["ratio"],
               f"plate {dam11['ratio']:.4f}", None),
        Result("forces", "box sideways force / lift (extra)",
               box[fine]["side"], "symmetry: 0", None, "{:.2g}"),
    ]
    if dam3:
        results += [
            Result("forces", "3-D plate push / hand, 5 mm (extra)",
                   dam3["ratio"], f"2-D: {dam[0.005]['ratio']:.4f}", None),
            Result("forces", "3-D plate pressure centre / hand, 5 mm "
                   "(extra)", dam3["centre"],
                   f"across / (W/2) {dam3['across']:.4f}", None),
        ]
    text_3d = "" if not dam3 else f"""
In 3-D (`tests/validation/scenes/dam_plate_3d.ini`: the plate across a
channel W = {CHANNEL:g} m wide, {dam3['n']} fluid particles at 5 mm) the
push is {dam3['ratio']:.4f} of its hand figure (times W) and the centre
of pressure {dam3['centre']:.4f} of its height; across the channel it
sits at {dam3['across']:.4f} of the middle W/2, from the moment about y
(z F_x): the torque's other components, which 2-D does not have.
"""
    rows = "\n".join(
        f"| {dx * 1e3:g} | {box[dx]['ratio']:.4f} | {dam[dx]['ratio']:.4f} "
        f"| {dam[dx]['centre']:.4f} |" for dx in spacings)
    frows = "\n".join(
        f"| {dx * 1e3:g} | {flt[dx]['n']} | {flt[dx]['ratio']:.4f} | "
        f"{flt[dx]['foot']:.5f} | {flt[dx]['hand']:.5f} | "
        f"{(flt[dx]['foot'] - flt[dx]['hand']) * 1e3:+.2f} | "
        f"{flt[dx]['swing'] * 1e3:.2f} |" for dx in fspacings)
    text = f"""`sph_world_body_force` gives the force the fluid exerts on each
solid: minus the fluid-boundary pair terms of the force pass, gathered
per body (README, "Forces on solids"). Two settled tanks (2 s, the
hydrostatic case's fluid: k = 2e5 Pa, nu = 0.01 m^2/s), h = dx, mirrored
walls, checked against hydrostatics by hand:

- `tests/validation/scenes/buoyancy_2d.ini`: a box 0.08 m x 0.06 m held
  with its centre {BOX_DEPTH:g} m under water. Archimedes' lift is
  rho_c g A: rho0 g A = {1000 * G * BOX_AREA:.2f} N/m, times
  1 + p_c / k = {1 + 1000 * G * BOX_DEPTH / 2e5:.4f} for the water
  compressed around it.
- `tests/validation/scenes/dam_plate_2d.ini`: a plate standing on the
  floor with water of depth H = {dam[fine]['H']:.5f} m (its mass at rho0)
  on one side. It is pushed with rho0 g H^2 / 2 (1 - 2 eps / 3) at
  H/3 (1 - 7 eps / 12) above the floor, eps = rho0 g H / k =
  {dam[fine]['eps']:.4f} (the weakly compressible column, to first order:
  this module's docstring); the moment about its foot is the torque
  about the origin minus q x F.

- `scenes/floating_box_2d.ini`: a box 0.1 m x 0.06 m of 500 kg/m^3,
  free to translate (`obstacle.density`; `csrc/floating.c`), let go
  2 cm under the surface of water 0.15 m deep in a tank 0.4 m wide. At
  rest it displaces its own mass: a draft s = rho_b h_b / rho0 = 0.03 m
  below the level H = (n dx^2 (1 - rho0 g H0 / (2 k)) + w_b s) / L, n
  dx^2 the area the water's lattice fills at rho0 (n its particles,
  those inside the box left out), compressed on average by
  rho0 g H0 / (2 k), H0 = 0.15 m. Its foot's height is the mean over
  t = 1.5 to 2.5 s, sampled every 0.01 s: the heave (period about 0.5 s)
  still rings then. The figure is the draft below the hand level over s.

| dx [mm] | box lift / hand | plate push / hand | centre of pressure / hand |
|---|---|---|---|
{rows}

| dx [mm] | water particles | floating draft / hand | foot, mean [m] | foot by hand [m] | difference [mm] | foot's swing over 1.5-2.5 s [mm] |
|---|---|---|---|---|---|---|
{frows}

The floating box converges to Archimedes' draft with the spacing. The
box floats slightly high, by about a tenth of a spacing at 10 mm and
less at finer spacings. The hand level has an ambiguity of its own: the
particles' mass is rho0 dx^2 / S (S = 1.000862, the lattice's kernel
sum), so the water's mass over rho0 is n dx^2 / S, 0.09 % less than the
area its lattice fills, which would put the level and the foot 0.13 mm
lower: differences under about 0.1 mm are within the hand figure's own
uncertainty.

The lift converges to Archimedes' figure: at the coarsest spacing the box
is 8 x 6 particles and its corners, where the fluid's packing is
disturbed, carry a large share of its surface. The centre of pressure
converges to H/3 likewise. The plate's push converges slowly: it stays
about 1.2 % under its hand figure at 5 and 2.5 mm
({(1 - dam[fine]['ratio']) * 100:.2f} % at {fine * 1e3:g} mm), and was
0.85 % under at 1.25 mm (0.9915, one run outside the suite). It is not the compressibility term: a
run at 10 times the stiffness, outside the suite, was 1.2 % under at
5 mm after its own. With h = 1.1 dx at {fine * 1e3:g} mm the lift is
{box11['ratio']:.4f} and the push {dam11['ratio']:.4f}. The box's
sideways force is {box[fine]['side']:.1e} of its lift: the tank is
symmetric about the box, and only the settled packing breaks the
symmetry. The full run judges the finest spacing, 2.5 mm, against 2 %
(the hydrostatic case's tolerance: these forces integrate that
pressure); the quick run reports its figures. The floating box's draft
is judged at 5 mm against the same 2 %, in the quick run too (its
spacings are the full run's); 2.5 mm runs with the extras, which keeps
`make validate` inside its 30 minutes.
{text_3d}"""
    return Section("6. Forces on solids", results, text,
                   ["forces_convergence.png"])
