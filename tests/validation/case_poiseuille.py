"""Case 3: Poiseuille flow (Morris, Fox & Zhu 1997). A channel periodic
along x, driven by a body force: the steady profile against
u(y) = F y (L - y) / (2 nu), the start-up against the series solution, and
the effective viscosity of the discrete Laplacian. And Couette flow, the
same channel under a lid that moves (a moving obstacle): u(y) = U y / L
and its start-up series."""

from __future__ import annotations

import numpy as np

from common import Result, Section, VSCENES, World, plt, save

L, F, NU = 1e-3, 1e-4, 1e-6
UMAX = F * L * L / (8 * NU)
TIMES = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0]


def series(y, t, terms=200):
    """Morris et al. (1997) eq. (21): the start-up from rest."""
    u = F / (2 * NU) * y * (L - y)
    for n in range(terms):
        k = 2 * n + 1
        u -= (4 * F * L * L / (NU * np.pi ** 3 * k ** 3)
              * np.sin(np.pi * y * k / L)
              * np.exp(-k * k * np.pi * np.pi * NU * t / (L * L)))
    return u


U_LID = 1.25e-5    # couette_2d.ini: the lid's speed [m/s]


def couette_series(y, t, terms=400, U=U_LID, depth=L, nu=NU):
    """Couette start-up from rest, the lid at y = depth moving at U from
    t = 0 (by separation of variables; Morris et al. 1997 test the same
    flow): u = U y/L + sum_n 2U (-1)^n / (n pi) sin(n pi y/L) exp(-nu n^2
    pi^2 t/L^2), which is 0 at t = 0 (the sine series of y/L)."""
    u = U * y / depth
    for n in range(1, terms):
        u += (2 * U * (-1) ** n / (n * np.pi) * np.sin(n * np.pi * y / depth)
              * np.exp(-nu * n * n * np.pi ** 2 * t / (depth * depth)))
    return u


# couette_gravity_2d.ini: depth, lid speed, viscosity, the lid's start
GRAVITY_COUETTE = {"depth": 0.1, "U": 0.01, "nu": 1e-2}
GRAVITY_START = 1.0
GRAVITY_TIMES = [0.2, 0.8]   # s after the lid starts


CORRECTED = ["fluid.gradient_correction=true"]
# and with extrapolated walls, whose pressure is linear (Adami et al. 2012)
EXTRAPOLATED = CORRECTED + ["fluid.boundary_pressure=extrapolated"]


def gravity_couette(gravity: bool, threads: int = 0, extra=()):
    """Largest |u - u_series| / U at GRAVITY_TIMES after the lid starts,
    in the settled channel with gravity or without (the control), with
    the scene changed by extra."""
    prof = profiles_of(VSCENES / "couette_gravity_2d.ini",
                       ([] if gravity else ["simulation.gravity=0 0"]) +
                       list(extra),
                       [GRAVITY_START + t for t in GRAVITY_TIMES], threads)
    c = GRAVITY_COUETTE
    return [float(np.max(np.abs(u - couette_series(
        y, t - GRAVITY_START, **c))) / c["U"]) for t, y, u in prof]


def profiles_of(scene, overrides=(), times=TIMES, threads: int = 0):
    """(t, y, u_x) of the fluid at each of times."""
    w = World(scene, overrides=list(overrides), threads=threads)
    profiles = []
    for t in times:
        w.run_until(t)
        y = w.positions()[:, 1]
        u = w.velocities()[:, 0]
        profiles.append((w.time, y, u))
    w.close()
    return profiles


def run(correction: bool, threads: int = 0):
    return profiles_of(VSCENES / "poiseuille_2d.ini",
                       [f"fluid.viscosity_correction={str(correction).lower()}"],
                       threads=threads)


def couette_errors(profiles):
    """Largest |u - u_series| / U over each sampled time."""
    return [float(np.max(np.abs(u - couette_series(y, t))) / U_LID)
            for t, y, u in profiles]


def fit_viscosity(y, u):
    """nu_eff and the slip length d of u = F/(2 nu)(y + d)(L + d - y), by
    least squares over nu (linear in 1/nu) for each d on a fine grid."""
    best = None
    for d in np.linspace(-0.5, 1.0, 301) * 2.5e-5:
        g = (y + d) * (L + d - y) * F / 2
        inv = float(np.dot(g, u) / np.dot(g, g))
        err = float(np.sum((u - g * inv) ** 2))
        if best is None or err < best[0]:
            best = (err, 1 / inv, d)
    return best[1], best[2]


def errors(profiles):
    """Largest |u - u_series| / u_max over each sampled time."""
    return [float(np.max(np.abs(u - series(y, t))) / UMAX)
            for t, y, u in profiles]


def lattice_shear_factor(h: float = 1.0) -> float:
    """C of the viscosity form (2.8) on the unit square lattice, summed
    here independently of the library: the x component of
    8 sum_j (v_ij.x_ij)/(r^2 + 0.01h^2) grad W_ij for u_x = y^2/2."""
    alpha = 5 / (14 * np.pi * h * h)
    n = int(np.ceil(2 * h))
    a, b = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1))
    a, b = a.ravel().astype(float), b.ravel().astype(float)
    r = np.hypot(a, b)
    m = (r > 0) & (r < 2 * h)
    a, b, r = a[m], b[m], r[m]
    q = r / h
    dwdq = -3 * np.clip(2 - q, 0, None) ** 2 + 12 * np.clip(1 - q, 0, None) ** 2
    xij = np.stack([-a, -b], 1)
    vij = np.stack([-b * b / 2, 0 * b], 1)
    grad = (alpha / h) * dwdq[:, None] * xij / r[:, None]
    term = 8 * (np.sum(vij * xij, 1) / (r * r + 0.01 * h * h))[:, None] * grad
    return float(term[:, 0].sum())


def gravity_text(heavy) -> str:
    """Case 3's paragraph on Couette flow under gravity (extras)."""
    if not heavy:
        return ""
    (g1, g2), (z1, z2), (c1, c2), (e1, e2) = heavy
    t1, t2 = GRAVITY_TIMES
    return f"""
Couette flow under gravity (`couette_gravity_2d.ini`, `EXTRAS=1` only): a
channel 0.1 m deep at 40 particles across, nu = 1e-2 m^2/s, k = 2.5e5
Pa, filled to the lid, settles for {GRAVITY_START:g} s, then the lid slides at
0.01 m/s. Gravity does not enter the exact solution (it is balanced by
the hydrostatic pressure), but it does enter the report's scheme: {t1:g}
and {t2:g} s after the start the largest error is {g1 * 100:.1f} % and
{g2 * 100:.1f} % of U with gravity against {z1 * 100:.2f} % and
{z2 * 100:.2f} % without (the control, the same scene with
`simulation.gravity = 0 0`). The profile under gravity runs ahead of the
series and overshoots the lid (exploratory runs: mid-channel u = 0.87 U
0.8 s after the start and 1.65 U after 1.6 s, where the series gives
0.50 U), the same with iisph, each wall model and 4
times the stiffness, and a quarter of the gravity gives a fifth of the
error (0.074 at 0.8 s).

The cause, shown in `tests/test_correction.c`: the pressure
acceleration (2.7) is exact for a linear pressure only on an ordered
lattice. Shear the lattice (rows shifted a quarter spacing each) and
the hydrostatic pressure pushes every particle sideways at 0.0101 g,
ten times the viscous accelerations here (nu U / L^2 = 0.01 m/s^2),
towards where the upper rows were shifted; wider kernels shrink it but do
not remove it (exploratory: h = 1.2 dx, 17 %; 1.5 dx, 7.9 %; 2 dx,
4.9 % of U at 0.8 s). `fluid.gradient_correction = true` corrects the
kernel gradient of the pressure term by the matrix of Bonet & Lok
(1999), which makes it exact for linear fields in any arrangement
(`csrc/correction_dim.h`): the same scene then reads {c1 * 100:.2f} % and
{c2 * 100:.2f} % of U. What is left sits in the five rows beside the floor,
where the fluid slides over the wall's fixed lattice under the full
pressure. It is not the mirrored wall's pressure p_b = p_i, which is not
linear: with extrapolated walls (`fluid.boundary_pressure =
extrapolated`, Adami et al. 2012), whose pressure continues the fluid's
hydrostatic one, it reads {e1 * 100:.2f} % and {e2 * 100:.2f} % of U. With
h = 1.2 dx as well the error is 0.34 % at 0.8 s and 0.64 % at 1.6 s, as
without gravity (exploratory runs). What is left is the symmetric form
itself: it is exact for a linear pressure only where B_j = B_i, not in
the rows beside the wall, where B changes from row to row. An
exploratory build with the difference form -(1/rho_i) sum_j V_j (p_j -
p_i) B_i grad W_ij (and V_b (p_b - p_i) for the walls), exact for any
linear pressure with the extrapolated walls, read 0.39 % and 0.53 % of
U here; but it exchanges no equal and opposite forces and, lacking the
symmetric form's push of the constant part, let particles through the
walls of the dam break and of the wave flume within 0.3 s, so it is
not offered. The Poiseuille and Couette cases
above run without gravity, where the report's scheme is exact to the
figures shown; slow viscous flows under gravity need the correction.
"""


def case(out, quick: bool, threads: int = 0, extras: bool = False) -> Section:
    raw = run(False, threads)
    cor = run(True, threads)
    nu_raw, slip_raw = fit_viscosity(*raw[-1][1:])
    nu_cor, slip_cor = fit_viscosity(*cor[-1][1:])
    steady = errors(cor)[-1]
    transient = max(errors(cor))
    predicted = lattice_shear_factor()
    lid = profiles_of(VSCENES / "couette_2d.ini", threads=threads)
    lid_err = couette_errors(lid)
    heavy = (gravity_couette(True, threads),
             gravity_couette(False, threads),
             gravity_couette(True, threads, CORRECTED),
             gravity_couette(True, threads, EXTRAPOLATED)) if extras else None

    p = plt()
    fig, axs = p.subplots(1, 2, figsize=(9, 4), sharey=True)
    yy = np.linspace(0, L, 200)
    for ax, prof, title in [(axs[0], raw, "(2.8) as in the report"),
                            (axs[1], cor, "with the lattice correction")]:
        for t, y, u in prof:
            o = np.argsort(y)
            ax.plot(y[o] / L, u[o] / UMAX, ".", ms=2)
            ax.plot(yy / L, series(yy, t) / UMAX, "k-", lw=0.8)
        ax.set_xlabel("y / L")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("u / u_max")
    fig.suptitle("Poiseuille start-up: particles (dots), series solution "
                 "(lines), t = " + ", ".join(f"{t:g}" for t in TIMES) + " s")
    fig.tight_layout()
    save(fig, out / "poiseuille.png")

    fig, ax = p.subplots(figsize=(5.4, 4))
    for t, y, u in lid:
        o = np.argsort(y)
        ax.plot(y[o] / L, u[o] / U_LID, ".", ms=2)
        ax.plot(yy / L, couette_series(yy, t) / U_LID, "k-", lw=0.8)
    ax.set_xlabel("y / L")
    ax.set_ylabel("u / U")
    ax.set_title("Couette start-up under a moving lid:\nparticles (dots), "
                 "series (lines)", fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, out / "couette.png")

    results = [
        Result("poiseuille", "steady max |u - u_exact| / u_max", steady,
               "<= 0.02", steady <= 0.02),
        Result("poiseuille", "start-up max |u - u_series| / u_max", transient,
               "<= 0.02", transient <= 0.02),
        Result("poiseuille", "nu_eff / nu of (2.8) on the lattice", nu_raw / NU,
               f"lattice {predicted:.4f} +- 2 %",
               abs(nu_raw / NU / predicted - 1) <= 0.02),
        Result("poiseuille", "nu_eff / nu with the correction", nu_cor / NU,
               "1 +- 2 %", abs(nu_cor / NU - 1) <= 0.02),
        Result("poiseuille", "wall slip length / dx (extra)", slip_cor / 2.5e-5,
               "Morris walls", None),
        Result("poiseuille", "Couette, moving lid: steady max |u - U y/L| / U",
               lid_err[-1], "<= 0.02", lid_err[-1] <= 0.02),
        Result("poiseuille", "Couette, moving lid: start-up max error / U",
               max(lid_err), "<= 0.02", max(lid_err) <= 0.02),
    ]
    if heavy:
        (g1, g2), (z1, z2), (c1, c2), (e1, e2) = heavy
        results.append(Result(
            "poiseuille", f"Couette, g = 9.81: max error / U at "
            f"{GRAVITY_TIMES[1]:g} s (extra)", g2,
            f"g = 0: {z2:.4f}; {GRAVITY_TIMES[0]:g} s: {g1:.4f}", None))
        results.append(Result(
            "poiseuille", "Couette, g = 9.81, gradient corrected (extra)", c2,
            f"{GRAVITY_TIMES[0]:g} s: {c1:.4f}", None))
        results.append(Result(
            "poiseuille", "Couette, g = 9.81, corrected, extrapolated walls "
            "(extra)", e2, f"{GRAVITY_TIMES[0]:g} s: {e1:.4f}", None))
    text = f"""`tests/validation/scenes/poiseuille_2d.ini` is the case of Morris et
al. (1997): L = 1 mm, F = 1e-4 m/s^2, nu = 1e-6 m^2/s (u_max = 1.25e-5 m/s,
Re = 0.0125), 40 particles across, periodic along x. Profiles are compared
at t = {", ".join(f"{t:g}" for t in TIMES)} s with the series solution
(their eq. 21); the effective viscosity and a slip length are fitted to the
profile at t = 1 s.

Measured effective viscosity of the Laplacian form (2.8): nu_eff =
{nu_raw / NU:.4f} nu. The lattice sum predicts it: on the square lattice the
fluid starts on (and keeps at this Reynolds number), shear is felt only
through the four diagonal neighbours, and 2(d+2) sum_j V_j (v_ij.x_ij) /
(r^2 + 0.01 h^2) grad W_ij applied to u = y^2/2 gives C = {predicted:.4f}
instead of 1 (derived in `csrc/kernel.h`, tested in `test_kernel`); on a
hexagonal packing it would be 0.970. `fluid.viscosity_correction = true`
divides the term by C, which gives nu_eff = {nu_cor / NU:.4f} nu. The walls
use the velocities of Morris et al. (v_b = -(d_b/d_i) v_i, beta <= 1.5),
leaving a slip length of {slip_cor / 2.5e-5:.3f} dx (with v_b = 0 it was
0.38 dx). Steady error {steady * 100:.2f} %, start-up error at most
{transient * 100:.2f} % of u_max. Without the correction the profile is
{(1 / (nu_raw / NU) - 1) * 100:.0f} % too fast.

Couette flow (`tests/validation/scenes/couette_2d.ini`): the same channel
without the body force, under a lid three spacings thick that moves along
x at U = {U_LID:g} m/s from t = 0 (an `[obstacle]` with a velocity,
wrapping around the periodic axis), with the viscosity correction. The
fluid feels the lid only through the no-slip term with the wall's
velocity, v_i - v_b. Against u = U y/L and its start-up series (Morris et
al. 1997) at the same times: largest error {max(lid_err) * 100:.2f} % of U
during the start-up, {lid_err[-1] * 100:.3f} % at t = {lid[-1][0]:g} s.
{gravity_text(heavy)}"""
    return Section("3. Poiseuille and Couette flow", results, text,
                   ["poiseuille.png", "couette.png"])
