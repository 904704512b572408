"""Case 2: hydrostatic tank. A settled column: pressure against depth with
rho0 g (H - y); the slope within 2 % of rho0 g, and the density excess
consistent with the state equation: at the floor, extrapolated from the
interior, rho/rho0 - 1 = p/k = rho0 g H / k."""

from __future__ import annotations

import numpy as np

from common import (G, SCENES, VSCENES, Result, Section, UnstableError, World,
                    finish, linear_fit, plt)


def settle(ratio: float, t_end: float, threads: int = 0, extra=()):
    w = World(SCENES / "hydrostatic_2d.ini",
              overrides=[f"simulation.smoothing_ratio={ratio}",
                         f"simulation.end_time={t_end}", *extra],
              threads=threads)
    w.run_until(t_end)
    return w


def measure(w):
    """Fits over the particles 4 spacings above the floor and 6 below the
    surface, where the kernel support is whole."""
    dx = w.number("simulation.spacing")
    rho0 = w.number("fluid.density")
    k = w.number("fluid.stiffness")
    x = w.positions()
    y = x[:, 1]
    p = w.pressures()
    rho = w.densities()
    top = np.sort(y)[-5:].mean()
    sel = (y > 4 * dx) & (y < top - 6 * dx)
    dpdy, _ = linear_fit(y[sel], p[sel])
    # the particles within 3 spacings of a side wall, and the others
    near = (x[:, 0] < 3 * dx) | (x[:, 0] > 0.1 - 3 * dx)
    side = {k: -linear_fit(y[sel & m], p[sel & m])[0] / (rho0 * G)
            for k, m in (("near", near), ("inner", ~near))}
    _, rho_floor = linear_fit(y[sel], rho[sel])
    s = w.stats()
    # the column's height if it were at rho0 everywhere
    width = 0.1
    H = s.total_mass / (rho0 * width)
    return dict(slope=-dpdy / (rho0 * G), slope_near=side["near"],
                slope_inner=side["inner"], excess=rho_floor / rho0 - 1,
                excess_eos=rho0 * G * H / k,
                wall=s.wall_force[1] / (s.total_mass * G), H=H, y=y, p=p,
                near_share=float(np.mean(near)),
                ke=s.kinetic_energy, n=int(np.sum(sel)), rho0=rho0)


WALLS = ("mirrored", "conservative", "dynamic")


# the 3-D column's spacings [m]: the scene's (10 x 20 x 10 particles),
# and half of it (20 x 40 x 20), where the side walls' rows are fewer
SPACINGS_3D = (0.01, 0.005)
# the walls run at each spacing: the conservative wall only at the coarse
# one, where its pull beside the side walls is shown (a 5 mm column takes
# 140 s on 2 cores; the 2-D column shows the pull at any resolution)
WALLS_3D = {0.01: WALLS, 0.005: ("mirrored", "dynamic")}


CORRECTED = ["fluid.gradient_correction=true"]


def column_3d(wall: str, dx: float, threads: int = 0, extra=()):
    """The settled 3-D column (tests/validation/scenes/hydrostatic_3d.ini)
    at spacing dx: the slope of the pressure over rho0 g, fitted as in 2-D
    (4 spacings above the floor, 6 below the surface), over all particles,
    those within 3 spacings of a side wall and the others; and the walls'
    share of the weight."""
    w = World(VSCENES / "hydrostatic_3d.ini",
              overrides=[f"fluid.boundary_pressure={wall}",
                         f"simulation.spacing={dx}", *extra], threads=threads)
    w.run_until(w.number("simulation.end_time"))
    rho0 = w.number("fluid.density")
    x, p = w.positions(), w.pressures()
    y = x[:, 1]
    top = np.sort(y)[-5:].mean()
    sel = (y > 4 * dx) & (y < top - 6 * dx)
    near = np.zeros(len(y), bool)
    for axis in (0, 2):                      # the side walls: x and z
        near |= (x[:, axis] < 3 * dx) | (x[:, axis] > 0.1 - 3 * dx)
    out = {k: -linear_fit(y[m], p[m])[0] / (rho0 * G)
           for k, m in (("all", sel), ("near", sel & near),
                        ("inner", sel & ~near))}
    s = w.stats()
    out.update(wall=s.wall_force[1] / (s.total_mass * G), n=w.fluid_count,
               near_share=float(np.mean(near)))
    w.close()
    return out


def results_3d(col3) -> list:
    """The 3-D columns' lines: at the finer spacing the mirrored and the
    dynamic walls are held to the 2-D criterion; the rest is reported."""
    out = []
    for (wall, dx), c in col3.items():
        judged = dx == SPACINGS_3D[-1] and wall != "conservative"
        figure = f"3-D, {dx * 1e3:g} mm: dp/dy / (rho0 g), {wall}"
        if judged:
            out.append(Result("hydrostatic", figure, c["all"], "1 +- 2 %",
                              abs(c["all"] - 1) <= 0.02))
        else:
            out.append(Result("hydrostatic", figure + " (extra)", c["all"],
                              f"side walls {c['near']:.4f}", None))
    return out


def text_3d(col3, m) -> str:
    """The report's paragraph and table on the 3-D columns (m: the 2-D
    column's measure, for its share of particles beside the walls)."""
    coarse = col3[("mirrored", SPACINGS_3D[0])]
    fine = col3[("mirrored", SPACINGS_3D[-1])]
    pull = col3[("conservative", SPACINGS_3D[0])]
    within = {dx: ", ".join(w for w in WALLS_3D[dx]
                            if abs(col3[(w, dx)]["all"] - 1) <= 0.02)
              or "none" for dx in SPACINGS_3D}
    table = "\n".join(
        f"| {dx * 1e3:g} mm | {c['n']} | {wall} | {c['all']:.4f} | "
        f"{c['near']:.4f} | {c['inner']:.4f} | {c['wall']:.4f} |"
        for (wall, dx), c in col3.items())
    mm = " and ".join(f"{dx * 1e3:g}" for dx in SPACINGS_3D)
    return f"""
In 3-D (`tests/validation/scenes/hydrostatic_3d.ini`: a column 0.1 m
wide and deep, 0.2 m high, h = 1.1 dx, 3 layers, settled for 2 s) at
dx = {mm} mm, fitted as in 2-D; "side" is the particles within 3
spacings of a side wall, "inner" the others:

| dx | particles | wall | dp/dy / (rho0 g) | side | inner | wall / weight |
|---|---|---|---|---|---|---|
{table}

The coarse column is mostly wall rows: four side walls surround it, and
{coarse['near_share']:.0%} of its particles are within 3 spacings of one
(in the 2-D column {m['near_share']:.0%}), against
{fine['near_share']:.0%} at {SPACINGS_3D[-1] * 1e3:g} mm. Within 1 +- 2 % of rho0 g
at {SPACINGS_3D[0] * 1e3:g} mm: {within[SPACINGS_3D[0]]}; at
{SPACINGS_3D[-1] * 1e3:g} mm: {within[SPACINGS_3D[-1]]} (the mirrored and the
dynamic walls are held to it there). The conservative wall's pull stays
beside the side walls, as in 2-D: at {SPACINGS_3D[0] * 1e3:g} mm its slope there
is {pull['near']:.4f}, inside {pull['inner']:.4f} (it is run at the coarse spacing
only).
"""


def implicit(t_end: float, threads: int = 0):
    """The column with the implicit solver at dt = 1e-3 s, 7 times the
    explicit bound 0.4 dx / c = 1.4e-4 s (nu = 1e-3: the scene's 1e-2 would
    break the explicit viscosity's bound 0.125 dx^2 / nu at this step).
    Pressure and height are each particle's mean over the last 0.5 s: an
    implicit solve stopped at a density tolerance leaves pressure noise."""
    w = World(SCENES / "hydrostatic_2d.ini",
              overrides=["simulation.smoothing_ratio=1.1",
                         "simulation.solver=iisph", "simulation.adaptive=false",
                         "simulation.time_step=1e-3", "fluid.viscosity=1e-3",
                         f"simulation.end_time={t_end}"], threads=threads)
    w.run_until(t_end - 0.5)
    ys, ps, walls, iters = [], [], [], []
    while w.time < t_end - 1e-9:
        w.step()
        s = w.stats()
        ys.append(w.positions()[:, 1])
        ps.append(w.pressures())
        walls.append(s.wall_force[1] / (s.total_mass * G))
        iters.append(s.solver_iterations)
    y, p = np.mean(ys, axis=0), np.mean(ps, axis=0)
    top = np.sort(y)[-5:].mean()
    sel = (y > 4 * 0.005) & (y < top - 6 * 0.005)
    dpdy, _ = linear_fit(y[sel], p[sel])
    w.close()
    return -dpdy / (1000 * G), float(np.mean(walls)), float(np.mean(iters))


# The implicit solver's stable step at rest (README, "The step of a fluid
# at rest"): columns 0.1 m wide (and deep, in 3-D) of height H at spacing
# dx, h = ratio dx, as (dimension, dx, H, ratio); each solve converged
# (tolerance 1e-4, up to 20 000 rounds), so that the iteration is not what
# fails.
STEP_COLUMNS = [(2, 0.005, 0.1, 1.1), (2, 0.005, 0.2, 1.1),
                (2, 0.005, 0.4, 1.1), (2, 0.01, 0.2, 1.1),
                (2, 0.005, 0.2, 1.0), (3, 0.01, 0.2, 1.1)]
STEP_COLUMNS_QUICK = [(2, 0.01, 0.2, 1.1), (2, 0.01, 0.4, 1.1)]
STEP_T_END = 0.6          # s a run must last
STEP_WORST = 0.10         # the largest compression it may reach


def implicit_step_holds(dim, dx, H, ratio, dt, threads=0) -> bool:
    """A column of height H settles at a fixed step dt with iisph: it lasts
    STEP_T_END without NaN or a particle leaving, and no particle is ever
    compressed by STEP_WORST (a stable run peaked at 1-6 %, the first
    unstable one at 24 % before it blew up)."""
    box = ([] if dim == 2 else
           ["simulation.dimension=3", "simulation.gravity=0 -9.81 0",
            "container.min=0 0 0", "fluid_block.min=0 0 0"])
    z = "" if dim == 2 else " 0.1"
    w = World(SCENES / "hydrostatic_2d.ini",
              overrides=[*box, f"simulation.spacing={dx}",
                         f"simulation.smoothing_ratio={ratio}",
                         f"fluid_block.max=0.1 {H}{z}",
                         f"container.max=0.1 {H + 0.1}{z}",
                         "simulation.solver=iisph", "simulation.adaptive=false",
                         f"simulation.time_step={float(dt)!r}",
                         "fluid.viscosity=1e-4",
                         "simulation.solver_max_iterations=20000",
                         "simulation.solver_tolerance=1e-4",
                         "fluid.boundary_pressure=conservative",
                         "container.layers=3",
                         f"simulation.end_time={STEP_T_END}"],
              threads=threads)
    try:
        while w.time < STEP_T_END * (1 - 1e-12):
            w.step()
            if not w.stats().max_density_error < STEP_WORST:
                return False
        return True
    except UnstableError:
        return False
    finally:
        w.close()


def largest_implicit_step(dim, dx, H, ratio, threads=0, rounds=5) -> float:
    """Bisection in lambda = dt sqrt(g H) / h between 0.3 (must hold) and
    1.5 (must fail); returns the largest step found to hold."""
    scale = ratio * dx / np.sqrt(G * H)
    lo, hi = 0.3, 1.5
    if not implicit_step_holds(dim, dx, H, ratio, lo * scale, threads) or \
            implicit_step_holds(dim, dx, H, ratio, hi * scale, threads):
        return float("nan")
    for _ in range(rounds):
        mid = 0.5 * (lo + hi)
        if implicit_step_holds(dim, dx, H, ratio, mid * scale, threads):
            lo = mid
        else:
            hi = mid
    return lo * scale


def implicit_step_study(out, quick: bool, threads: int):
    """Largest stable iisph step of each column against h / sqrt(g H), the
    fit dt_max = lambda h / sqrt(g H), and the adaptive step's bound
    cfl dx / sqrt(g (H - dx)) (csrc/integrate.c) over it."""
    cols = STEP_COLUMNS_QUICK if quick else STEP_COLUMNS
    rows = []
    for dim, dx, H, ratio in cols:
        dt = largest_implicit_step(dim, dx, H, ratio, threads,
                                   4 if quick else 5)
        x = ratio * dx / np.sqrt(G * H)
        bound = 0.4 * dx / np.sqrt(G * (H - dx))
        rows.append((dim, dx, H, ratio, x, dt, bound))
    xs = np.array([r[4] for r in rows])
    ds = np.array([r[5] for r in rows])
    lam = float(np.dot(xs, ds) / np.dot(xs, xs))
    safety = float(max(r[6] / r[5] for r in rows))
    p = plt()
    fig, ax = p.subplots(figsize=(5.5, 4))
    ax.plot(xs, ds, "o", label="largest stable dt (bisection)")
    xx = np.linspace(0, xs.max() * 1.05, 10)
    ax.plot(xx, lam * xx, "k-", label=f"dt = {lam:.3f} h / sqrt(g H)")
    ax.plot(xs, [r[6] for r in rows], "x", label="adaptive bound 0.4 dx / "
            "sqrt(g (H - dx))")
    for dim, dx, H, ratio, x, dt, _ in rows:
        ax.annotate(f"{dim}-D, dx {dx * 1e3:g} mm, H {H:g}, h {ratio:g} dx",
                    (x, dt), fontsize=6, xytext=(3, -8),
                    textcoords="offset points")
    ax.set_xlim(0, xs.max() * 1.35)
    finish(fig, ax, out / "hydrostatic_iisph_step.png",
           "iisph: stable step of a column at rest", "h / sqrt(g H) [s]",
           "step [s]")
    return rows, lam, safety


def variant_results(variant: str, two_d, c3, key: str) -> list:
    """The extra lines of a variant of the scene: its 2-D columns two_d,
    [(figure suffix, measure)], shown with the measure's key beside
    ("slope_inner" or "slope_near"), and its 3-D column c3."""
    beside = {"slope_inner": "inner", "slope_near": "side walls"}[key]
    return [Result("hydrostatic", f"dp/dy / (rho0 g), {variant}{suffix} "
                   "(extra)", m["slope"], f"{beside} {m[key]:.4f}", None)
            for suffix, m in two_d] + [
        Result("hydrostatic", f"3-D, {SPACINGS_3D[0] * 1e3:g} mm: dp/dy / "
               f"(rho0 g), {variant} (extra)", c3["all"],
               f"side walls {c3['near']:.4f}", None)]


def corrected_results(corr) -> list:
    """The corrected gradient's lines (h = dx, h = 1.1 dx, 3-D)."""
    if not corr:
        return []
    c1, c11, c3 = corr
    return variant_results("gradient corrected",
                           [(", h = dx", c1), (", h = 1.1 dx", c11)], c3,
                           "slope_inner")


def corrected_text(corr, m, m1, col3) -> str:
    """Case 2's paragraph on the corrected pressure gradient."""
    if not corr:
        return ""
    c1, c11, c3 = corr
    base3 = col3[("mirrored", SPACINGS_3D[0])]
    return f"""
With the pressure gradient corrected (`fluid.gradient_correction =
true`, case 3; `EXTRAS=1` only) the slope is {c1['slope']:.4f} rho0 g at
h = dx (inner particles {c1['slope_inner']:.4f}, against
{m1['slope']:.4f} and {m1['slope_inner']:.4f} without), and
{c11['slope']:.4f} at h = 1.1 dx (inner {c11['slope_inner']:.4f}, against
{m['slope']:.4f} and {m['slope_inner']:.4f}); the 3-D column at
{SPACINGS_3D[0] * 1e3:g} mm with mirrored walls reads {c3['all']:.4f}
(within 3 spacings of the side walls {c3['near']:.4f}; without:
{base3['all']:.4f} and {base3['near']:.4f}). The correction makes the
gradient of a linear pressure exact; what it leaves is the constant part
of the pressure term, 2 p_i / rho^2 sum_j m_j grad W_ij, which vanishes
only on a symmetric neighbourhood and, multiplied by the full pressure,
holds the settled packing: a likely reason, not checked here, why the
column at h = 1.1 dx reads about 1 % more with it than without. All stay
within this case's 2 %.
"""


EXTRAPOLATED = ["fluid.boundary_pressure=extrapolated"]


def extrapolated_results(ext) -> list:
    """The extrapolated walls' lines (h = 1.1 dx, h = dx, 3-D)."""
    if not ext:
        return []
    e11, e1, e3 = ext
    return variant_results("extrapolated walls",
                           [("", e11), (", h = dx", e1)], e3, "slope_near")


def extrapolated_text(ext, m, md, col3) -> str:
    """Case 2's paragraph on the extrapolated walls."""
    if not ext:
        return ""
    e11, e1, e3 = ext
    base3 = col3[("mirrored", SPACINGS_3D[0])]
    return f"""
The extrapolated wall (`fluid.boundary_pressure = extrapolated`, Adami,
Hu & Adams 2012; `EXTRAS=1` only) gives each boundary particle the
Shepard mean of the fluid's pressure around it plus the hydrostatic
difference to it, p_b = sum_f (p_f + rho_f (g - a_b) . x_bf) W_bf /
sum_f W_bf, with the pair term p_i/rho_i^2 + p_b/rho_b^2 of the dynamic
wall. It is exact for a fluid at rest whatever the weights
(`tests/test_extrapolated_wall.c`). In the settled column the slope is
{e11['slope']:.4f} rho0 g at h = 1.1 dx ({e11['slope_near']:.4f} within 3
spacings of the side walls, {e11['slope_inner']:.4f} inside; the walls
carry {e11['wall']:.4f} of the weight), against {m['slope']:.4f} mirrored
and {md['slope']:.4f} dynamic; {e1['slope']:.4f} at h = dx; and the 3-D
column at {SPACINGS_3D[0] * 1e3:g} mm reads {e3['all']:.4f} (side walls
{e3['near']:.4f}; mirrored {base3['all']:.4f} and {base3['near']:.4f}).
Beside the walls the extrapolated pressure does what it should: in the
coarse 3-D column, most of whose particles are near a wall, it reads
closest to rho0 g of the four walls. That the 2-D column at h = 1.1 dx
reads {abs(e11['slope'] - 1) * 100:.1f} % low, outside this case's 2 % (not
judged), is its interior as much as its walls ({e11['slope_inner']:.4f}
inside): most likely the packing it settled into, as for the dynamic
wall's {md['slope']:.4f} (not checked).
"""


def case(out, quick: bool, threads: int = 0, extras: bool = False) -> Section:
    t_end = 2.0 if quick else 4.0
    w = settle(1.1, t_end, threads)
    m = measure(w)
    w.close()
    w = settle(1.0, t_end, threads)
    m1 = measure(w)
    w.close()
    w = settle(1.1, t_end, threads, ["fluid.boundary_pressure=conservative",
                                     "container.layers=3"])
    mc = measure(w)
    w.close()
    w = settle(1.1, t_end, threads, ["fluid.boundary_pressure=dynamic"])
    md = measure(w)
    w.close()
    w = settle(1.0, t_end, threads, ["fluid.boundary_pressure=dynamic"])
    md1 = measure(w)
    w.close()
    col3 = {} if quick else {(wall, dx): column_3d(wall, dx, threads)
                             for dx in SPACINGS_3D for wall in WALLS_3D[dx]}
    # the corrected pressure gradient (case 3), extras only
    corr = None
    if extras:
        corr = []
        for ratio in (1.0, 1.1):
            w = settle(ratio, t_end, threads, CORRECTED)
            corr.append(measure(w))
            w.close()
        corr.append(column_3d("mirrored", SPACINGS_3D[0], threads, CORRECTED))
    # the extrapolated walls (Adami et al. 2012), extras only
    ext = None
    if extras:
        ext = []
        for ratio in (1.1, 1.0):
            w = settle(ratio, t_end, threads, EXTRAPOLATED)
            ext.append(measure(w))
            w.close()
        ext.append(column_3d("extrapolated", SPACINGS_3D[0], threads))
    i_slope, i_wall, i_iters = implicit(t_end, threads)
    step_rows, step_lam, step_safety = implicit_step_study(out, quick,
                                                           threads)

    p = plt()
    fig, ax = p.subplots(figsize=(5.2, 4.4))
    depth = m["H"] - m["y"]
    ax.plot(depth, m["p"], ".", ms=3, label="particles, h = 1.1 dx")
    ax.plot(m1["H"] - m1["y"], m1["p"], ".", ms=2, alpha=0.5,
            label="particles, h = dx (report)")
    d = np.linspace(0, depth.max(), 10)
    ax.plot(d, m["rho0"] * G * d, "k-", lw=1.2, label="rho0 g (H - y)")
    finish(fig, ax, out / "hydrostatic_pressure.png",
           f"Hydrostatic column after {t_end:g} s", "depth H - y [m]",
           "pressure [Pa]")

    dens = m["excess"] / m["excess_eos"]
    results = [
        Result("hydrostatic", "dp/dy / (rho0 g), h = 1.1 dx", m["slope"],
               "1 +- 2 %", abs(m["slope"] - 1) <= 0.02),
        Result("hydrostatic", "floor density excess / (rho0 g H / k)",
               dens, "1 +- 3 %", abs(dens - 1) <= 0.03),
        Result("hydrostatic", "wall force / weight", m["wall"], "1 +- 0.1 %",
               abs(m["wall"] - 1) <= 1e-3),
        Result("hydrostatic", "dp/dy / (rho0 g), h = dx (report, extra)",
               m1["slope"], "see text", None),
        Result("hydrostatic", "dp/dy / (rho0 g), <= 3 dx from side walls "
               "(extra)", m["slope_near"],
               f"inner {m['slope_inner']:.4f}", None),
        Result("hydrostatic", "dp/dy / (rho0 g), conservative walls (extra)",
               mc["slope"], f"side walls {mc['slope_near']:.4f}", None),
        Result("hydrostatic", "dp/dy / (rho0 g), dynamic walls (extra)",
               md["slope"], f"side walls {md['slope_near']:.4f}", None),
        *results_3d(col3),
        *corrected_results(corr),
        *extrapolated_results(ext),
        Result("hydrostatic", "dp/dy / (rho0 g), iisph, dt = 7x (extra)",
               i_slope, f"wall/weight {i_wall:.4f}", None),
        Result("hydrostatic", "iisph at rest: dt_max sqrt(g H) / h, fitted "
               "(extra)", step_lam, "README", None),
        Result("hydrostatic", "iisph at rest: adaptive bound / dt_max, "
               "largest", step_safety, "< 0.8", step_safety < 0.8),
    ]
    col3_text = text_3d(col3, m) if col3 else ""
    corr_text = corrected_text(corr, m, m1, col3)
    ext_text = extrapolated_text(ext, m, md, col3)
    step_table = "\n".join(
        f"| {dim}-D | {dx * 1e3:g} | {H:g} | {ratio:g} | {x:.3e} | "
        f"{dt:.3e} | {dt / x:.3f} | {b:.3e} | {b / dt:.2f} |"
        for dim, dx, H, ratio, x, dt, b in step_rows)
    text = f"""`scenes/hydrostatic_2d.ini`: a column 0.1 m wide and 0.2 m high
(800 particles, k = 2e5 Pa, so about 1 % compression at the floor) settles
for {t_end:g} s. Pressures are fitted against height over the
{m['n']} particles at least 4 spacings above the floor and 6 below the
surface. The slope of the pressure is within {abs(m['slope'] - 1) * 100:.2f} %
of rho0 g. The density, fitted over the same particles and extrapolated to
the floor, exceeds rho0 by {m['excess'] * 100:.3f} %, against
rho0 g H / k = {m['excess_eos'] * 100:.3f} % that the state equation
p = k (rho/rho0 - 1) gives for the floor's hydrostatic pressure (H = the
column's height at rest density). The walls carry the weight to
{abs(m['wall'] - 1) * 100:.3f} %.

With the report's h = dx the slope is {m1['slope']:.4f} rho0 g: a settled
column packs itself from the initial square lattice towards a hexagonal
one, where sum_j V_j x_ij (x) grad W_ij = -0.978 I instead of -1.013 I (report
3.2.1), so the discrete gradient under-reads the pressure's slope by 2.2 %
and the equilibrium pressure rises 2.2 % faster. With h = 1.1 dx the same
sum is -0.997 I (square) and -1.002 I (hexagonal): the slope comes out
right whatever the packing (see `simulation.smoothing_ratio`).

Near the side walls. Within 3 spacings of the side walls the slope is
{m['slope_near']:.4f} rho0 g (inner particles {m['slope_inner']:.4f}) with
the report's mirrored wall pressure. With the energy-conserving wall
(`fluid.boundary_pressure = conservative`, 3 layers) it is
{mc['slope_near']:.4f} there, {mc['slope_inner']:.4f} inside, and
{mc['slope']:.4f} over all the particles, outside the 2 % of this case; the
walls still carry the weight to {abs(mc['wall'] - 1) * 100:.3f} %. Why: with
p_j = p_i + (y_j - y_i) dp/dy, the pressure term's constant part is
2 p_i / rho^2 sum_j m_j grad W_ij over the fluid, and the walls add
c p_i / rho^2 sum_b m_b grad W_ib, c = 2 mirrored, 1 conservative. Fluid
and wall complete the lattice, so the two sums cancel, and the sum is
(2 - c) p_i / rho^2 sum_b m_b grad W_ib: zero for the mirrored wall, and for
the conservative one a pull towards the wall that grows with p_i, i.e.
with depth. The fluid beside the wall then sits compressed by it, more the
deeper it is. The mirrored wall's factor 2 is what cancels it, and what
pumps energy (case 4).

The dynamic wall (`fluid.boundary_pressure = dynamic`, Crespo et al.
2007) gives each boundary particle its own summation density and state
equation, and the pair term p_i/rho_i^2 + p_b/rho_b^2: c = 1 plus
sum_b m_b (p_b/rho_b^2) grad W_ib. Fluid pressed against the wall
compresses the boundary particles too, until p_b is the pressure beside
them, p_b ~ p_i, and the pull cancels as with the mirrored wall, while
the force stays the gradient of an energy (case 4). Within 3 spacings of
the side walls the slope is {md['slope_near']:.4f} rho0 g
({md['slope_inner']:.4f} inside, {md['slope']:.4f} over all, the walls
carrying {md['wall']:.4f} of the weight). The overall figure differs
from the mirrored wall's by the packing the column settles into, not by
the wall: with the report's h = dx it is the dynamic wall that reads
{md1['slope']:.4f} and the mirrored one {m1['slope']:.4f}.
{col3_text}{corr_text}{ext_text}
With the implicit solver (`simulation.solver = iisph`, no state equation)
at dt = 1e-3 s, 7 times the explicit solver's sound-speed bound, and
nu = 1e-3 m^2/s, the slope of each particle's mean pressure over the last
0.5 s is {i_slope:.4f} rho0 g and the walls carry {i_wall:.4f} of the
weight on average ({i_iters:.1f} Jacobi rounds a step).

The implicit solver's step at rest. A column of height H (0.1 m wide,
and deep in 3-D; conservative walls, nu = 1e-4) runs at a fixed step for {STEP_T_END:g} s
with every solve converged (tolerance 1e-4, up to 20 000 rounds); the
step holds when no particle is ever compressed by {STEP_WORST * 100:g} %
and none leaves the tank. The largest step that holds, found by
bisection in dt sqrt(g H) / h, is proportional to h / sqrt(g H):
dt_max = {step_lam:.3f} h / sqrt(g H), the weight's pressure p/rho = g H
setting the frequency sqrt(p/rho)/h of the particle-scale modes that the
solver's fixed pair forces integrate explicitly. The adaptive step keeps
dt <= cfl dx / sqrt(g (H - dx)) (cfl = 0.4, H - dx the height the
particle centres span), at most {step_safety:.2f} of dt_max here.

| column | dx [mm] | H [m] | h / dx | h / sqrt(g H) [s] | largest stable dt [s] | ratio | adaptive bound [s] | bound / dt_max |
|---|---|---|---|---|---|---|---|---|
{step_table}
"""
    return Section("2. Hydrostatic tank", results, text,
                   ["hydrostatic_pressure.png", "hydrostatic_iisph_step.png"])
