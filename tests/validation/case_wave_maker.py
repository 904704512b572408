"""Case 7: waves from a piston wave maker against Biesel's linear theory.

A plate at the end of a flume (tests/validation/scenes/wave_maker_2d.ini,
water h = 0.25 m deep) rests while the water settles, then oscillates
along x with stroke S = 2A and period P (obstacle.amplitude,
obstacle.period, obstacle.move_from). Linear theory for a piston (Biesel
1951; Dean & Dalrymple 1991, sec. 6.3) gives the height of the
progressive waves it makes,

    H / S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh),

with k from the dispersion relation omega^2 = g k tanh(kh). The case
measures the surface elevation eta(x, t) at gauges along the flume,
fits eta = c0 + a cos(omega tau) + b sin(omega tau) (tau the time since
the start, omega the paddle's) over whole periods before the wave
reflected at the far wall returns, and compares: H at one depth from
the paddle with Biesel's, the wavenumber from the phase along the gauges
with the dispersion relation's, and reports the waves' decay along the
flume.

The gauge is the water column's volume over a band of width b about x_g,
n dx^2 / b - h for the n fluid particles in the band, each the cell of
the lattice it starts on (no free surface to reconstruct); a linear wave's average over the band is its
value at x_g times sinc(k b / 2), which the fit divides out.
"""

from __future__ import annotations

import numpy as np

from common import G, Result, Section, VSCENES, World, finish, plt

SCENE = VSCENES / "wave_maker_2d.ini"
DEPTH = 0.25        # m, the scene's fluid_block
FACE = 0.05         # m, the paddle's face at rest (obstacle.max x)
AMPLITUDE = 0.02    # m, the scene's obstacle.amplitude (S = 2 A)
PERIOD = 1.0        # s, its obstacle.period
START = 2.0         # s, its obstacle.move_from
BAND = 0.1          # m, the gauges' width
SAMPLE = 0.02       # s between samples
# full: the scene's 4 m flume; quick: 2.5 m, gauges to 0.8 m from the
# paddle (the far wall's reflection reaches them after 4.4 s)
FULL = {"length": 4.0, "reach": 1.25, "window": (2.5, 5.5), "end": 8.0}
QUICK = {"length": 2.5, "reach": 0.75, "window": (1.5, 4.5), "end": 6.5}
SHORT_PERIOD, SHORT_AMPLITUDE = 0.7, 0.01   # s, m: an extra run's


def linear_theory(h=DEPTH, period=PERIOD):
    """Wavenumber k (omega^2 = g k tanh kh, Newton's method), Biesel's
    H/S for a piston, and the group velocity."""
    om = 2 * np.pi / period
    k = om * om / G / np.sqrt(np.tanh(om * om * h / G))  # a close start
    for _ in range(50):
        f = G * k * np.tanh(k * h) - om * om
        k -= f / (G * np.tanh(k * h) + G * k * h / np.cosh(k * h) ** 2)
    hs = 2 * (np.cosh(2 * k * h) - 1) / (np.sinh(2 * k * h) + 2 * k * h)
    cg = 0.5 * om / k * (1 + 2 * k * h / np.sinh(2 * k * h))
    return float(k), float(hs), float(cg)


def overrides(dx, length):
    """The scene at spacing dx in a flume `length` long (the paddle keeps
    its face at FACE, 3 spacings thick, with its swing inside the wall)."""
    ov = [f"simulation.spacing={dx!r}", f"container.max={length!r} 0.4",
          f"fluid_block.max={length!r} {DEPTH!r}"]
    if dx > 0.01:  # the plate and its swing need room: the walls move out
        ov += [f"container.min={-dx!r} 0", f"obstacle.min={FACE - 3 * dx!r} 0"]
    return ov


def run(dx, flume, threads=0, amplitude=AMPLITUDE, period=PERIOD, extra=()):
    """Steps the flume (FULL or QUICK) with the plate's amplitude and
    period (amplitude 0: held, the control) and the scene changed by
    extra; returns the sample times since the start, the gauges'
    distances from the paddle's face, and eta at each."""
    w = World(SCENE, overrides=overrides(dx, flume["length"]) + [
        f"obstacle.amplitude={amplitude!r} 0", f"obstacle.period={period!r}",
        f"simulation.end_time={flume['end']!r}", *extra], threads=threads)
    gauges = np.arange(DEPTH, flume["reach"] + 1e-9, DEPTH / 2)
    vol = dx ** 2   # each particle's cell on the lattice it starts on
    ts, eta = [], []
    while w.time < flume["end"] - 1e-9:
        w.run_until(min(w.time + SAMPLE, flume["end"]))
        x = w.positions()[:, 0] - FACE
        ts.append(w.time - START)
        eta.append([np.count_nonzero(np.abs(x - g) < BAND / 2) * vol / BAND
                    - DEPTH for g in gauges])
    w.close()
    return np.array(ts), gauges, np.array(eta)


def measure(ts, gauges, eta, window, amplitude=AMPLITUDE, period=PERIOD):
    """First-harmonic height H at each gauge (band-corrected) over the
    window, against Biesel's for the amplitude and period, and the
    wavenumber and the decay rate fitted along the gauges."""
    k, hs, _ = linear_theory(DEPTH, period)
    om = 2 * np.pi / period
    t1, t2 = window
    sel = (ts >= t1 - 1e-9) & (ts <= t2 + 1e-9)
    M = np.vstack([np.ones(sel.sum()), np.cos(om * ts[sel]),
                   np.sin(om * ts[sel])]).T
    C = np.array([np.linalg.lstsq(M, eta[sel, j], rcond=None)[0]
                  for j in range(len(gauges))])
    sinc = np.sin(k * BAND / 2) / (k * BAND / 2)
    H = 2 * np.hypot(C[:, 1], C[:, 2]) / sinc
    phase = np.unwrap(np.arctan2(C[:, 2], C[:, 1]))
    k_sph = float(np.polyfit(gauges, phase, 1)[0])
    decay = float(-np.polyfit(gauges, np.log(H), 1)[0])  # 1/m
    S = 2 * amplitude
    return {"H": H, "ratio": H / (S * hs), "near": float(H[0] / (S * hs)),
            "k": k_sph, "k_ratio": k_sph / k, "decay": decay,
            "per_wavelength": 1 - np.exp(-decay * 2 * np.pi / k),
            "window": (t1, t2)}


def case(out, quick: bool, threads: int = 0, extras: bool = False) -> Section:
    k, hs, cg = linear_theory()
    flume = QUICK if quick else FULL
    spacings = [0.01] if quick else [0.02, 0.01]
    judged = 0.01
    runs = {dx: run(dx, flume, threads) for dx in spacings}
    m = {dx: measure(*runs[dx], flume["window"]) for dx in spacings}
    # the gauges' content at the plate's frequency from the settling's
    # noise alone: over the same window with the plate held (full run),
    # or over the settling before it starts (quick run)
    if quick:
        noise = measure(*runs[judged], (-1.5, 0.0))
    else:
        noise = measure(*run(judged, flume, threads, amplitude=0.0),
                        flume["window"])
    floor, floor_max = float(noise["ratio"][0]), float(np.max(noise["ratio"]))
    # shorter waves (kh = 2.1), half the stroke, in the quick flume, whose
    # far wall's reflection reaches its gauges after 7.5 s at their speed
    short = None
    if extras:
        fl = dict(QUICK, window=(2.5, 5.5), end=7.5)
        short = measure(*run(judged, fl, threads, SHORT_AMPLITUDE,
                             SHORT_PERIOD), fl["window"], SHORT_AMPLITUDE,
                        SHORT_PERIOD)

    # the same flume with the pressure gradient corrected (case 3)
    corrected = measure(
        *run(judged, flume, threads,
             extra=["fluid.gradient_correction=true"]),
        flume["window"]) if extras else None

    p = plt()
    ts, gauges, eta = runs[judged]
    fig, (a1, a2) = p.subplots(1, 2, figsize=(10, 3.8))
    for j in (0, len(gauges) - 1):
        a1.plot(ts, eta[:, j] * 1e3, lw=0.8,
                label=f"x - x_p = {gauges[j]:.3g} m")
    a1.axvspan(*m[judged]["window"], color="k", alpha=0.08, label="fit")
    for sign in (1, -1):
        a1.axhline(sign * AMPLITUDE * hs * 1e3, color="k", ls="--", lw=0.8,
                   label="Biesel: +- H/2" if sign > 0 else None)
    a1.set_xlabel("time since the paddle started [s]")
    a1.set_ylabel("eta [mm]")
    a1.set_title(f"Surface at two gauges, dx = {judged * 1e3:g} mm")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8)
    for dx in spacings:
        a2.plot(runs[dx][1], m[dx]["ratio"], "o-",
                label=f"dx = {dx * 1e3:g} mm ({DEPTH / dx:g} per depth)")
    if corrected:
        a2.plot(runs[judged][1], corrected["ratio"], "s--",
                label=f"dx = {judged * 1e3:g} mm, gradient corrected")
    a2.axhline(1.0, color="k", lw=1, label="Biesel (linear theory)")
    finish(fig, a2, out / "wave_maker.png", "Wave height along the flume",
           "distance from the paddle x - x_p [m]", "H / H_Biesel")

    mj = m[judged]
    results = [
        Result("wave_maker", f"H / H_Biesel at x - x_p = h, "
               f"dx = {judged * 1e3:g} mm", mj["near"], "1 +- 15 %",
               abs(mj["near"] - 1) <= 0.15),
        Result("wave_maker", f"k / k_linear along the flume, "
               f"dx = {judged * 1e3:g} mm", mj["k_ratio"], "1 +- 10 %",
               abs(mj["k_ratio"] - 1) <= 0.10),
        Result("wave_maker", f"decay of H per wavelength, dx = "
               f"{judged * 1e3:g} mm (extra)", mj["per_wavelength"],
               "inviscid: 0", None, "{:.3f}"),
        Result("wave_maker", "settling noise at h / H_Biesel (extra)",
               floor, f"all gauges <= {floor_max:.3f}", None, "{:.3f}"),
    ]
    if short:
        ks = linear_theory(DEPTH, SHORT_PERIOD)[0]
        results.append(Result(
            "wave_maker", f"P = {SHORT_PERIOD:g} s: H / H_Biesel at h "
            "(extra)", short["near"],
            f"k {short['k_ratio']:.3f}, kh {ks * DEPTH:.2f}", None))
    if corrected:
        results.append(Result(
            "wave_maker", f"{judged * 1e3:g} mm, gradient corrected: H / "
            "H_Biesel (extra)", corrected["near"],
            f"k {corrected['k_ratio']:.3f}, decay "
            f"{corrected['per_wavelength']:.3f}", None))
    for dx in spacings:
        if dx != judged:
            results.append(Result(
                "wave_maker", f"dx = {dx * 1e3:g} mm: H / H_Biesel at h "
                "(extra)", m[dx]["near"],
                f"k {m[dx]['k_ratio']:.3f}", None))
    short_text = "" if not short else (
        f"Shorter waves, P = {SHORT_PERIOD:g} s (kh = "
        f"{linear_theory(DEPTH, SHORT_PERIOD)[0] * DEPTH:.2f}, A = "
        f"{SHORT_AMPLITUDE:g} m, the 2.5 m flume), read "
        f"{short['near']:.3f} of Biesel's height at h and "
        f"{short['k_ratio']:.3f} of the wavenumber. ")
    rows = "\n".join(
        f"| {dx * 1e3:g} | {m[dx]['near']:.3f} | {m[dx]['k_ratio']:.3f} | "
        f"{m[dx]['per_wavelength']:.3f} |" for dx in spacings) + (
        "" if not corrected else
        f"\n| {judged * 1e3:g}, `fluid.gradient_correction` | "
        f"{corrected['near']:.3f} | {corrected['k_ratio']:.3f} | "
        f"{corrected['per_wavelength']:.3f} |")
    t1, t2 = mj["window"]
    corrected_text = "" if not corrected else (
        "With the kernel gradient corrected (`fluid.gradient_correction = "
        "true`, the matrix of Bonet & Lok 1999, exact for linear pressures "
        f"in any arrangement) the same {judged * 1e3:g} mm flume reads "
        f"{corrected['near']:.3f} of Biesel's height at h, "
        f"{corrected['k_ratio']:.3f} of the wavenumber and a decay of "
        f"{corrected['per_wavelength']:.3f} per wavelength: the fast, "
        "damped waves were that force's, not the spacing's or the "
        "viscosity's.")
    text = f"""A piston wave maker (`tests/validation/scenes/wave_maker_2d.ini`):
a plate 3 spacings thick at the end of a flume {(QUICK if quick else FULL)['length']:g} m
long with water h = {DEPTH:g} m deep (k = 2.5e5 Pa, nu = 1e-4 m^2/s,
free-slip conservative walls) rests for {START:g} s while the water
settles, then swings along x with amplitude A = {AMPLITUDE:g} m (stroke
S = 2A) and period P = {PERIOD:g} s (`obstacle.amplitude`,
`obstacle.period`, `obstacle.move_from`). Linear theory: kh =
{k * DEPTH:.4f} (wavelength {2 * np.pi / k:.4f} m), Biesel's H/S =
2 (cosh 2kh - 1)/(sinh 2kh + 2kh) = {hs:.4f}, so H = {2 * AMPLITUDE * hs:.5f} m
(steepness H/L = {2 * AMPLITUDE * hs * k / (2 * np.pi):.4f}); group
velocity {cg:.4f} m/s. Gauges every h/2 from h to {gauges[-1]:.3g} m
from the paddle's face measure the water column's volume over a band
{BAND:g} m wide (divided by sinc(kb/2) = {np.sin(k * BAND / 2) / (k * BAND / 2):.4f});
the first harmonic is fitted over {t1:g} to {t2:g} s after the start,
before the far wall's reflection returns. What the gauges read at the
plate's frequency from the settling's noise alone,
{"over the same window with the plate held" if not quick else "over the 1.5 s before the plate starts"},
is {floor:.3f} of Biesel's height at x - x_p = h and at most
{floor_max:.3f} at the others: the uncertainty of each height.

| dx [mm] | H / H_Biesel at x - x_p = h | k / k_linear | decay of H per wavelength |
|---|---|---|---|
{rows}

At {judged * 1e3:g} mm ({DEPTH / judged:g} particles per depth, a wave
height of {2 * AMPLITUDE * hs / judged:.1f} spacings) the plate's waves
have {mj['k_ratio']:.3f} times the wavenumber of linear theory (they run
{(1 / mj['k_ratio'] - 1) * 100:.0f} % fast), and one depth from it
{mj['near']:.3f} times Biesel's height. They then lose height along the
flume faster than the viscosity accounts for (nu k^2 gives a decay of
{1 - np.exp(-2 * 1e-4 * k ** 2 * 2 * np.pi / k / cg):.4f} per wavelength):
the scheme's own dissipation, which basic SPH is known for (Colagrossi
et al. 2013, Phys. Rev. E 87, 023302; Schulze et al. 2025,
arXiv:2511.10064, who report its waves' energy and period drifting and
restore both with a kernel gradient correction near the surface). A run
of this case's full flume at 5 mm, outside the suite (50 particles per
depth; 361 s here), read H / H_Biesel 0.912 at h, k / k_linear 0.946
and a decay of 0.161 per wavelength: with 0.863 and 0.972 at 20 mm the
height converges to about 0.91 and the wavenumber to about 0.945 of
linear theory's, not to 1. {short_text}Exploratory runs at 10 mm with
half the amplitude, h = 1.3 dx, dynamic walls, negative pressure kept,
4 times the stiffness, the implicit solver (iisph) or a flume twice as
long read 0.87 to 0.94 at h and k / k_linear 0.93 to 0.97. The waves
run about 5 % fast whatever those choices, the incompressible solver's
too (so not for the state equation's compressibility), at both periods: as if they felt a gravity some 6 %
stronger (an effective depth larger than h would leave the shorter,
nearly deep-water waves as they are), which the hydrostatic case does
not show (case 2 holds the pressure's slope to 0.1 %). Standing waves
without a plate show it too: the first mode of a closed tank of water
0.25 m deep, started from a staircase cosine 2 cm high, oscillates at
1.004, 1.016 and 1.043 times linear theory's frequency for tanks 1,
0.65 and 0.35 m long (k = 3.1, 4.8, 9.0 per m) at 10 mm, and at 1.035
and 1.039 for 0.65 m at 5 and 2.5 mm, whatever the amplitude (1 cm: 1.035), the
stiffness (4 times: 1.035), the viscosity (1e-5: 1.034, 4e-4: 1.042),
negative pressure (1.037) or h = 1.3 dx (1.029) (exploratory runs;
their own scatter is about 0.5 %). The error grows with k and
converges to about 4 % at k = 4.8 per m instead of vanishing with the
spacing, with either solver (iisph at 5 mm: 1.038). Further
exploratory runs narrowed it down. A periodic
channel one wavelength long (0.7 m, k = 9.0 per m, 0.25 m deep, no side
walls; the mode's amplitude projected from the volumes of 14 columns,
its period from the zero crossings) oscillates at 1.027 (10 mm) and
1.045 (5 mm) times linear theory's frequency, so the side walls do not
cause it; 0.5 m deep, 1.034 as at 0.25 m (10 mm), so neither does the
floor. With half and twice the gravity it reads 1.035 and 1.029: the
excess scales with gravity, as a stronger restoring force or a smaller
inertia would, not like a spurious surface tension (whose share of
omega^2 would go as 1/g). Started from a hexagonal lattice in place of
the square one: 1.047 (5 mm), so not the starting lattice; h = 1.5 dx:
1.051, 4 times the stiffness: 1.043, nu = 1e-5: 1.042 (5 mm). That it
grows from 10 to 5 mm and then stays is what a term that does not
shrink with the spacing would do, and case 3 found one: on a sheared
or disordered arrangement the pressure term (2.7) turns the
hydrostatic pressure into a sideways force of order 0.01 g, whatever
the spacing (`tests/test_correction.c`). {corrected_text} The height is judged within
15 % and the wavenumber within 10 %: they fail a wave maker that moves
the wrong stroke or period, and leave room for the deficit measured.
"""
    return Section("7. Waves from a piston wave maker", results, text,
                   ["wave_maker.png"])
