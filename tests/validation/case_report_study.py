"""Case 5: the reference report's analysis (chapter 5), on
tests/validation/scenes/study_2d.ini (400 particles, a block 0.1 m high):
average density deviation over time for the report's stiffnesses
(Fig. 5.1), for several viscosities (Fig. 5.2), for combinations of dt,
viscosity and k (Fig. 5.3), and the CFL statement made concrete: the
largest stable fixed dt for each k against h / sqrt(k / rho0)."""

from __future__ import annotations

import numpy as np

from common import (Result, Section, VSCENES, UnstableError, World, finish,
                    plt, save)
from sph_bridge.sweep import plot as sweep_plot, run_one

SCENE = VSCENES / "study_2d.ini"
CFL_SCENE = VSCENES / "cfl_2d.ini"
KS = ["2000", "6000", "10000", "15000", "20000"]


# A run blows up when its speeds run away: ten times the collision speed.
V_RUNAWAY = 10 * 0.25


def stable(k: float, dt: float, t_end: float, threads: int) -> bool:
    """A run with a fixed step is stable when it reaches t_end without NaN
    and without runaway speeds."""
    w = World(CFL_SCENE, overrides=[f"fluid.stiffness={k}",
                                    f"simulation.time_step={float(dt)!r}"],
              threads=threads)
    try:
        while w.time < t_end * (1 - 1e-12):
            w.step()
            if w.step_count % 20 == 0 and \
                    not w.stats().max_speed < V_RUNAWAY:
                return False
        return w.stats().max_speed < V_RUNAWAY
    except UnstableError:
        return False
    finally:
        w.close()


def largest_stable_dt(k: float, t_end: float, threads: int,
                      h: float = 0.005, rho0: float = 1000.0) -> float:
    """Bisection in log dt between a stable and an unstable step, starting
    from a bracket around h / c."""
    hc = float(h / np.sqrt(k / rho0))
    lo, hi = 0.1 * hc, 4.0 * hc
    while not stable(k, lo, t_end, threads):
        hi, lo = lo, lo / 4
        if lo < 1e-3 * hc:
            return float("nan")
    while stable(k, hi, t_end, threads):
        lo, hi = hi, hi * 4
    for _ in range(8):
        mid = float(np.sqrt(lo * hi))
        if stable(k, mid, t_end, threads):
            lo = mid
        else:
            hi = mid
    return lo


def study(out, files, key, values, column, name, title, threads):
    """A sweep of one key over values, plotted to name."""
    runs = {v: run_one(SCENE, key, v, every=10, threads=threads)
            for v in values}
    sweep_plot(runs, key, column, out / name, title)
    files.append(name)
    return runs


def case(out, quick: bool, threads: int = 0, extras: bool = False) -> Section:
    files = []
    # Fig. 5.1: stiffness at fixed viscosity and dt
    r51 = study(out, files, "fluid.stiffness", KS, "avg_density_error",
                "report_fig5_1_stiffness.png",
                "Fig. 5.1: stiffness, nu = 3e-3 m^2/s, dt = 2e-4 s", threads)
    # Fig. 5.2: viscosity at fixed stiffness and dt, with snapshots
    nus = ["1e-3", "3e-3", "1e-2"]
    study(out, files, "fluid.viscosity", nus, "avg_density",
          "report_fig5_2_viscosity.png",
          "Fig. 5.2 (d): viscosity, k = 6000 Pa, dt = 2e-4 s", threads)
    p = plt()
    fig, axs = p.subplots(1, 3, figsize=(10, 3))
    for ax, v in zip(axs, nus):
        w = World(SCENE, overrides=[f"fluid.viscosity={v}"], threads=threads)
        w.run_until(0.35)
        x = w.positions()
        ax.scatter(x[:, 0], x[:, 1], s=4, c=np.linalg.norm(w.velocities(),
                                                           axis=1),
                   cmap="viridis", vmin=0, vmax=1.2)
        ax.set_xlim(0, 0.3)
        ax.set_ylim(0, 0.2)
        ax.set_aspect("equal")
        ax.set_title(f"nu = {v} m^2/s, t = {w.time:.2f} s")
        w.close()
    fig.suptitle("Fig. 5.2 (a-c): particles coloured by speed")
    fig.tight_layout()
    save(fig, out / "report_fig5_2_particles.png")
    files.append("report_fig5_2_particles.png")
    # Fig. 5.3: combinations of dt, viscosity and stiffness
    combos = [("1e-4", "1e-3", "20000"), ("2e-4", "3e-3", "10000"),
              ("4e-4", "3e-3", "6000"), ("4e-4", "1e-2", "2000"),
              ("8e-4", "1e-2", "2000")]
    r53 = {}
    for dt, nu, k in combos:
        rows, status = run_one(SCENE, "simulation.time_step", dt,
                               sets=[f"fluid.viscosity={nu}",
                                     f"fluid.stiffness={k}"], every=5,
                               threads=threads)
        r53[f"{dt} s, nu {nu}, k {k}"] = (rows, status)
    sweep_plot(r53, "dt", "avg_density", out / "report_fig5_3_combinations.png",
               "Fig. 5.3: combinations (dt, nu, k)")
    files.append("report_fig5_3_combinations.png")
    # CFL: largest stable dt per k against h / c, c = sqrt(k / rho0)
    h, rho0 = 0.005, 1000.0
    kcfl = [2000, 6000, 20000, 60000] if quick else \
        [2000, 4000, 6000, 10000, 15000, 20000, 40000, 80000]
    t_cfl = 0.5 if quick else 1.0
    dts = np.array([largest_stable_dt(k, t_cfl, threads) for k in kcfl])
    hc = h / np.sqrt(np.array(kcfl) / rho0)
    lam = float(np.dot(hc, dts) / np.dot(hc, hc))  # dt_max = lambda h / c
    resid = dts - lam * hc
    r2 = 1 - float(np.sum(resid ** 2) / np.sum((dts - dts.mean()) ** 2))
    fig, ax = p.subplots(figsize=(5.5, 4))
    ax.plot(hc, dts, "o", label="largest stable dt (bisection)")
    xx = np.linspace(0, hc.max() * 1.05, 10)
    ax.plot(xx, lam * xx, "k-", label=f"dt = {lam:.3f} h / c")
    for k, a, b in zip(kcfl, hc, dts):
        ax.annotate(f"k={k}", (a, b), fontsize=7, xytext=(3, -8),
                    textcoords="offset points")
    finish(fig, ax, out / "report_cfl.png", "CFL: stable step against h / c",
           "h / sqrt(k / rho0) [s]", "largest stable dt [s]")
    files.append("report_cfl.png")

    def final(rows):
        return rows[-1]["avg_density_error"]

    amp = {k: float(np.std([r["avg_density_error"] for r in rows[len(rows) // 3:]]))
           for k, (rows, _) in r51.items()}
    results = [
        Result("report_ch5", "CFL: dt_max = lambda h/c, fitted lambda", lam,
               "0.1 .. 2 (CFL O(1))", 0.1 <= lam <= 2),
        Result("report_ch5", "CFL: R^2 of dt_max against h/c", r2, ">= 0.95",
               r2 >= 0.95),
        Result("report_ch5", "mean density error, k=2000 vs 20000 (extra)",
               final(r51["2000"][0]),
               f"k=20000: {final(r51['20000'][0]):.4f}", None),
    ]
    H_settled = 0.1 * 0.1 / 0.3   # the block's area over the box width
    table = "\n".join(
        f"| {k} | {final(r51[k][0]):+.4f} | "
        f"{1000 * 9.81 * H_settled / (2 * float(k)):.4f} | {amp[k]:.5f} | "
        f"{r51[k][1]} |" for k in KS)
    combo_lines = []
    for (dt, nu, k), (name, (rows, status)) in zip(combos, r53.items()):
        visc = 0.125 * 0.005 ** 2 / float(nu)
        acou = 0.005 / np.sqrt(float(k) / 1000)
        combo_lines.append(
            f"| {dt} | {nu} | {k} | {float(dt) / acou:.2f} | "
            f"{float(dt) / visc:.2f} | {status} |")
    cfl_table = "\n".join(f"| {k} | {a:.3e} | {b:.3e} | {b / a:.3f} |"
                          for k, a, b in zip(kcfl, hc, dts))
    text = f"""`tests/validation/scenes/study_2d.ini` plays the report's experiments:
400 particles, a block 0.1 m high released in a 0.3 x 0.2 m box, fixed
dt = 2e-4 s (the report's units are not stated; its k = 2000..20000 here
compress the block by rho0 g H / k = 49 % .. 5 %). `python -m
sph_bridge.sweep` made every curve.

Fig. 5.1 (nu = 3e-3 m^2/s): the mean density error of the settled fluid
(0.1 x 0.1 m spread over the 0.3 m box: H_s = 0.033 m) follows the state
equation's rho0 g H_s / (2k), and its spread after 0.5 s is about the same
for every k. With k = 2000 the fluid is too soft for the walls: pressed
into the floor it pushes particles through the two wall layers, as the
report says of small k ("it fails to create enough pressure in the
boundaries").

| k [Pa] | mean density error at the end | rho0 g H_s / (2k) | spread after 0.5 s | run |
|---|---|---|---|---|
{table}

Fig. 5.2 (k = 6000 Pa): a more viscous fluid spreads more slowly (the
snapshots at 0.35 s) and its first compression peak is lower, as in the
report's Fig. 5.2 (d).

Fig. 5.3: combinations. The step over the acoustic bound h/c and over the
viscous bound 0.125 h^2/nu (Morris et al. 1997) decides which run:

| dt [s] | nu [m^2/s] | k [Pa] | dt c / h | dt nu / (0.125 h^2) | run |
|---|---|---|---|---|---|
{chr(10).join(combo_lines)}

The CFL statement made concrete (`tests/validation/scenes/cfl_2d.ini`: two
blocks colliding at +-0.25 m/s in a box periodic in x and y, so that no
wall can fail first): with the time step fixed, each k is run for
{t_cfl:g} s and the largest stable step is found by bisection (stable: no
NaN and speeds below ten times the collision speed). The largest step is
proportional to h / c: dt_max = {lam:.3f} h / c (R^2 = {r2:.3f}), the
Courant condition with a critical number of {lam:.2f}.

| k [Pa] | h / c [s] | largest stable dt [s] | ratio |
|---|---|---|---|
{cfl_table}
"""
    return Section("5. The report's analysis (chapter 5)", results, text, files)
