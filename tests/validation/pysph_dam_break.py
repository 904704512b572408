"""pysph_dam_break.py - case 1's dam break (Martin & Moyce 1952, n^2 = 2)
run by PySPH (Ramachandran et al., pysph.readthedocs.io), an independent
SPH code, beside libsph, with the same front and the same figures:

    make validate-pysph [PYSPH_ARGS="--res 20,40,80,160 --reuse"]
    python tests/validation/pysph_dam_break.py --pysph-python PY
        [--res 20,40,80] [--out out/validation/pysph] [--reuse]

PySPH runs in its own environment (build/venv-pysph, PY), one child
process per resolution; this process (build/venv, with libsph) runs
libsph's case 1 at the same resolutions, measures both with
case_dam_break.front_x and metrics, and writes pysph_dam_break.csv,
pysph_dam_break.png and pysph_dam_break.md into --out.

The PySPH side is its WCSPHScheme, the "classical" weakly compressible
SPH of Gomez-Gesteira et al. (2010) as PySPH's own dam-break example
configures it: density by the continuity equation, Tait's equation with
gamma = 7 and c0 = 10 sqrt(2 g 2a), Monaghan's artificial viscosity
alpha = 0.1, XSPH, Hughes & Graham's wall density, Ferrari's update of
h, the Wendland quintic kernel with h = 1.3 dx, the PEC integrator, and
4 layers of wall particles on the lattice. It steps at the fixed
0.125 h / c0: with PySPH's adaptive step the a/h = 80 run went unstable
at T ~ 2 here. The geometry is libsph's scene at a = 1 m (the figures
are in T and Z, so a drops out): the column a x 2a in a tank 6a x 4a,
the fluid lattice a spacing from the walls' first layer, so the walls'
faces (half a spacing out) bound it as libsph's walls bound its column.
Nothing here is tuned: both codes run as their authors' examples set
them, and only the front is measured the same way.
"""

from __future__ import annotations

import argparse
import csv
import os
import pathlib
import subprocess
import sys

import numpy as np

A = 1.0                 # column width [m] on the PySPH side
TANK = (6.0, 4.0)       # tank (width, height) / a, as dam_break_2d.ini
LAYERS = 4              # PySPH's wall layers (its dam-break example)
HDX = 1.3               # h / dx (its example)
GAMMA, ALPHA, RHO0, G = 7.0, 0.1, 1000.0, 9.81
T_END, DT_SAMPLE = 3.5, 0.05    # as case_dam_break
RESOLUTIONS = (20, 40, 80)
T_OF = np.sqrt(A / (2 * G))     # t per unit of T = t sqrt(2g/a)


def sound_speed() -> float:
    """c0 = 10 sqrt(2 g H) for the column's height H = 2a."""
    return 10.0 * np.sqrt(2.0 * G * 2.0 * A)


def geometry(res: int):
    """Fluid and wall positions (n, 2) at dx = a / res: the lattice
    (i dx, j dx), walls on i <= 0, i > W/dx or j <= 0 (LAYERS deep), the
    fluid 1 <= i <= a/dx, 1 <= j <= 2a/dx; the faces at x = dx/2,
    x = W + dx/2 and y = dx/2."""
    dx = A / res
    nw, nh = round(TANK[0] * res), round(TANK[1] * res)
    i, j = np.meshgrid(np.arange(1 - LAYERS, nw + LAYERS + 1),
                       np.arange(1 - LAYERS, nh + 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    wall = (i <= 0) | (i > nw) | (j <= 0)
    walls = np.stack([i[wall], j[wall]], axis=1) * dx
    fi, fj = np.meshgrid(np.arange(1, res + 1), np.arange(1, 2 * res + 1),
                         indexing="ij")
    fluid = np.stack([fi.ravel(), fj.ravel()], axis=1) * dx
    return fluid, walls


def front_series(times, frames, res: int, neighbours: int):
    """T and Z of each frame (fluid positions, PySPH's frame of geometry()):
    the front of case_dam_break.front_x, from the left wall's face."""
    import case_dam_break as d
    dx = A / res
    T = np.asarray(times, dtype=float) / T_OF
    Z = np.array([d.front_x(x - dx / 2, dx, neighbours) / A
                  for x in frames])
    return T, Z


# ---- PySPH side (child process, build/venv-pysph) ---------------------------

def child(res: int, folder: str) -> int:
    """Runs PySPH at res into folder; writes fronts.npz there (t, x_K)."""
    import glob
    from pysph.base.kernels import WendlandQuintic
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application
    from pysph.solver.utils import load
    from pysph.sph.integrator import PECIntegrator
    from pysph.sph.scheme import WCSPHScheme

    dx = A / res
    h, c0 = HDX * dx, sound_speed()

    class DamBreak(Application):
        def create_scheme(self):
            return WCSPHScheme(["fluid"], ["boundary"], dim=2, rho0=RHO0,
                               c0=c0, h0=h, hdx=HDX, gy=-G, alpha=ALPHA,
                               beta=0.0, gamma=GAMMA, hg_correction=True,
                               update_h=True)

        def configure_scheme(self):
            times = list(np.arange(DT_SAMPLE, T_END + 1e-9, DT_SAMPLE) * T_OF)
            self.scheme.configure_solver(
                kernel=WendlandQuintic(dim=2), integrator_cls=PECIntegrator,
                adaptive_timestep=False, fixed_h=False, dt=0.125 * h / c0,
                tf=T_END * T_OF, output_at_times=times, pfreq=10 ** 9)

        def create_particles(self):
            f, w = geometry(res)
            m = dx * dx * RHO0
            fluid = get_particle_array(name="fluid", x=f[:, 0], y=f[:, 1],
                                       h=h, m=m, rho=RHO0)
            walls = get_particle_array(name="boundary", x=w[:, 0],
                                       y=w[:, 1], h=h, m=m, rho=RHO0)
            self.scheme.setup_properties([fluid, walls])
            return [fluid, walls]

    app = DamBreak(fname="dam_break")
    app.run(["--openmp", "-d", folder])
    files = sorted(glob.glob(os.path.join(folder, "dam_break_*.npz")),
                   key=lambda p: int(p.rsplit("_", 1)[1][:-4]))
    ts, xs = [], {}
    for k, path in enumerate(files):
        data = load(path)
        fl = data["arrays"]["fluid"]
        ts.append(data["solver_data"]["t"])
        xs[f"x{k}"] = np.stack([fl.get("x"), fl.get("y")], axis=1)
    np.savez(os.path.join(folder, "fronts.npz"), t=np.array(ts), **xs)
    return 0


# ---- this side (build/venv, libsph) -----------------------------------------

def run_pysph(python: str, res: int, folder: pathlib.Path, reuse: bool):
    """T, Z and the strict front of PySPH at res (a child process; with
    reuse, from the fronts.npz an earlier run left in folder, if any)."""
    import case_dam_break as d
    folder.mkdir(parents=True, exist_ok=True)
    if not (reuse and (folder / "fronts.npz").exists()):
        subprocess.run([python, __file__, "--child", str(res), str(folder)],
                       check=True, stdout=subprocess.DEVNULL)
    z = np.load(folder / "fronts.npz")
    frames = [z[f"x{k}"] for k in range(len(z["t"]))]
    T, Z = front_series(z["t"], frames, res, d.NEIGHBOURS)
    _, Zs = front_series(z["t"], frames, res, d.NEIGHBOURS_STRICT)
    return T, Z, Zs


def run_libsph(res: int):
    """T, Z and the strict front of libsph's case 1 at res."""
    import case_dam_break as d
    strict = []
    T, Z, w = d.run(res, strict=strict)
    w.close()
    return T, Z, np.array(strict)


def rows_of(code: str, res: int, T, Z, Zs, Te, Ze) -> dict:
    import case_dam_break as d
    speed, espeed, rms, (shift, rms_shift) = d.metrics(T, Z, Te, Ze)
    return {"code": code, "a_over_h": res, "front_speed": speed,
            "experiment_speed": espeed, "rms": rms,
            "rms_strict": d.metrics(T, Zs, Te, Ze)[2],
            "best_shift": shift, "rms_shifted": rms_shift}


def table(rows) -> str:
    """The rows as a markdown table."""
    out = ["| code | a/h | front speed dZ/dT | RMS rel. error of Z | RMS, "
           "front with >= 10 neighbours | best-fit shift dT (RMS then) |",
           "|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['code']} | {r['a_over_h']} | "
                   f"{r['front_speed']:.4f} | {r['rms']:.4f} | "
                   f"{r['rms_strict']:.4f} | {r['best_shift']:.2f} "
                   f"({r['rms_shifted']:.3f}) |")
    return "\n".join(out) + "\n"


def write_outputs(out: pathlib.Path, rows, series) -> None:
    """CSV, plot and markdown into out, each whole or not at all."""
    import case_dam_break as d
    from sph_bridge.options import replaced
    with replaced(out / "pysph_dam_break.csv") as tmp, open(tmp, "w") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v)
                         for k, v in r.items()})
    colour = {res: f"C{k}" for k, res in
              enumerate(sorted({res for _, res in series}))}
    d.plot_fronts(out / "pysph_dam_break.png",
                  "Dam break, n^2 = 2: libsph (solid) and PySPH (dashed)",
                  [(T, Z, colour[res] + ("-" if code == "libsph" else "--"),
                    1.2, f"{code} a/h = {res}")
                   for (code, res), (T, Z) in series.items()])
    text = (f"# Dam break: libsph beside PySPH\n\n"
            f"Generated by `make validate-pysph` "
            f"(tests/validation/pysph_dam_break.py; its docstring gives "
            f"PySPH's scheme). Front and figures as case 1 of "
            f"`make validate`; the experiment's speed over 1.4 <= T <= 3.3 "
            f"is {rows[0]['experiment_speed']:.3f}, the criteria speed within 5 % and RMS "
            f"<= 0.10.\n\n" + table(rows) +
            "\n![fronts](pysph_dam_break.png)\n")
    with replaced(out / "pysph_dam_break.md") as tmp, open(tmp, "w") as f:
        f.write(text)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="pysph_dam_break",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--pysph-python", help="Python of build/venv-pysph")
    ap.add_argument("--res", default=",".join(map(str, RESOLUTIONS)),
                    help="a/h, comma-separated")
    ap.add_argument("--out", default=None)
    ap.add_argument("--reuse", action="store_true",
                    help="measure the PySPH runs an earlier run left in "
                    "--out (its aRES/fronts.npz) instead of running them")
    ap.add_argument("--child", nargs=2, metavar=("RES", "DIR"),
                    help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        return child(int(a.child[0]), a.child[1])
    try:
        res = [int(r) for r in a.res.split(",")]
        if not res or min(res) < 4:
            raise ValueError
    except ValueError:
        ap.error(f"--res: {a.res!r} is not a list of a/h of at least 4")
    if not a.pysph_python:
        ap.error("--pysph-python is required (make validate-pysph sets it)")
    import case_dam_break as d
    import common
    out = pathlib.Path(a.out) if a.out else (common.ROOT / "out" /
                                             "validation" / "pysph")
    Te, Ze = d.experiment()
    rows, series = [], {}
    try:
        out.mkdir(parents=True, exist_ok=True)
        for r in res:
            for code in ("libsph", "PySPH"):
                T, Z, Zs = (run_libsph(r) if code == "libsph" else
                            run_pysph(a.pysph_python, r, out / f"a{r}",
                                      a.reuse))
                rows.append(rows_of(code, r, T, Z, Zs, Te, Ze))
                series[(code, r)] = (T, Z)
                print(table([rows[-1]]).splitlines()[-1], flush=True)
        write_outputs(out, rows, series)
    except subprocess.CalledProcessError as e:
        print(f"pysph_dam_break: PySPH failed (exit {e.returncode})",
              file=sys.stderr)
        return 1
    except OSError as e:
        from sph_bridge import options
        print(f"pysph_dam_break: {options.os_error(e)}", file=sys.stderr)
        return 1
    print(f"pysph_dam_break: {out / 'pysph_dam_break.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
