"""splishsplash.py - libsph's speed against SPlisHSPlasH (Bender et al.,
github.com/InteractiveComputerGraphics/SPlisHSPlasH), the open-source SPH
library of the SPH survey's authors, run through its PyPI wheel
pySPlisHSPlasH (C++ with OpenMP, AVX, single precision), on the cases of
csrc/bench/bench.c:

    make bench-splishsplash [SPLASH_ARGS="--threads 1,2 --repeat 3"]
    python tests/bench/splishsplash.py [--threads 1,2] [--repeat 3]
        [--cases 2d-1e5,3d-1e5] [--bench build/bench]
        [--csv build/bench_splishsplash.csv]

One run measures both codes, so their figures compare as ratios on a noisy
shared machine. libsph's figures are build/bench's own output for the same
cases (run here in the same session); SPlisHSPlasH runs one child process
per case and thread count (its singletons allow one simulation a process).

The cases measure the explicit solver's cost, fluid particle-steps per
second, on the bench's 2-D and 3-D dam breaks of about 1e5 particles
(2d-1e5, 3d-1e5): a = 1 m, column a x 2a (x a), tank 4a x 3a (x a), k =
1.2e7 Pa with gamma = 1, nu = 3e-4 m^2/s, cubic spline with support 2 dx,
boundary particles with Akinci et al.'s volumes, the same fluid lattice.
SPlisHSPlasH runs its WCSPH at the fixed step 0.4 dx / c that libsph's
adaptive step starts with; warm-up and timed steps are the bench's, and
each figure is the median of R batches.

Not the same in the two codes (tests/bench/README.md): SPlisHSPlasH
computes in single precision (libsph in double), samples its walls as one
layer on a surface (libsph: two lattice layers), searches neighbours in
3-D cells in 2-D as well, and sorts its particles along a z-curve (libsph:
cell order).
"""

from __future__ import annotations

import argparse
import csv
import ctypes
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# The bench's cases (csrc/bench/bench.c): dimension, column width a in
# particles, warm-up steps, timed steps; its scene at a = 1 m.
CASES = {"2d-1e5": (2, 224, 10, 20), "3d-1e5": (3, 37, 5, 10)}
TANK = [4.0, 3.0, 1.0]       # m
STIFFNESS, RHO0, NU = 1.2e7, 1000.0, 3e-4
WCSPH = 0            # SPlisHSPlasH's simulationMethod (doc/file_format.md)


# ---- SPlisHSPlasH side (child process) -------------------------------------

def _load_splash():
    """Imports pysplishsplash. The wheel bundles libGLdispatch but links
    the system's libGLX, whose constructor then calls into the bundled copy
    before it is set up (a segfault on import): loading the wheel's own
    pair first, globally, makes both resolve to the bundled libraries."""
    libs = os.path.join(sys.prefix, "lib", "python3*", "site-packages",
                        "pysplishsplash.libs")
    for name in ("libGLdispatch", "libGLX"):
        for path in glob.glob(os.path.join(libs, name + "-*")):
            ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    import pysplishsplash
    return pysplishsplash


# The unit cube centred on the origin, 12 triangles (OBJ): the tank's
# walls, scaled and moved by the scene.
UNIT_BOX = """\
v -0.5 -0.5 -0.5
v 0.5 -0.5 -0.5
v 0.5 0.5 -0.5
v -0.5 0.5 -0.5
v -0.5 -0.5 0.5
v 0.5 -0.5 0.5
v 0.5 0.5 0.5
v -0.5 0.5 0.5
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 4 8 7
f 4 7 3
f 1 5 8
f 1 8 4
f 2 3 7
f 2 7 6
"""


def splash_scene(spec: dict, box_obj: str) -> dict:
    """The SPlisHSPlasH scene (JSON, its doc/file_format.md) of one case.
    A regular fluid block has round(L / dx) - 1 particles a side, from
    start + dx on: the block [-dx/2, a + dx/2] puts them at dx/2 + i dx,
    on libsph's lattice."""
    dim, dx = spec["dim"], spec["dx"]
    lo = [-dx / 2, -dx / 2, -dx / 2 if dim == 3 else -1.0]
    hi = [1 + dx / 2, 2 + dx / 2, 1 + dx / 2 if dim == 3 else 1.0]
    # One layer of wall particles on the box's surface, one spacing from
    # the fluid as in SPlisHSPlasH's own scenes: the surface lies on
    # libsph's inner wall layer, dx/2 outside the tank (geometry.c).
    # (in 2-D the box's depth is immaterial: SPlisHSPlasH samples its
    # section z = 0)
    centre = [TANK[0] / 2, TANK[1] / 2, TANK[2] / 2 if dim == 3 else 0.0]
    scale = [TANK[0] + dx, TANK[1] + dx, TANK[2] + dx if dim == 3 else 1.0]
    return {
        "Configuration": {
            "pause": False, "sim2D": dim == 2, "particleRadius": dx / 2,
            "simulationMethod": WCSPH, "gravitation": [0, -9.81, 0],
            "timeStepSize": spec["dt"], "cflMethod": 0,
            "boundaryHandlingMethod": 0, "kernel": 0, "gradKernel": 0,
            "stiffness": STIFFNESS, "exponent": 1,
            "stopAt": 1e3},       # the step callback ends the run first
        "Materials": [{"id": "Fluid", "density0": RHO0,
                       "viscosity": NU, "viscosityMethod": 1}],
        "FluidBlocks": [{"denseMode": 0, "start": lo, "end": hi}],
        "RigidBodies": [{"geometryFile": box_obj, "translation": centre,
                         "scale": scale,
                         "isDynamic": False, "isWall": True,
                         "samplingMode": 1, "mapInvert": True}],
    }


def child(spec: dict) -> None:
    """Runs one case in this process and prints one RESULT line. Leaves
    by os._exit: the wheel's teardown crashes after a run, and by then the
    figures are out."""
    sph = _load_splash()
    work = spec["work"]          # the parent's temporary directory
    box = os.path.join(work, "box.obj")
    with open(box, "w") as f:
        f.write(UNIT_BOX)
    scene = os.path.join(work, "scene.json")
    with open(scene, "w") as f:
        json.dump(splash_scene(spec, box), f)
    base = sph.Exec.SimulatorBase()
    base.init(sceneFile=scene, useGui=False, outputDir=work,
              useCache=False, initialPause=False, stopAt=1e3)
    w, t, repeat = spec["warmup"], spec["timed"], spec["repeat"]
    marks: list[float] = []   # wall time at the end of each step

    def on_step() -> None:
        marks.append(time.perf_counter())
        if len(marks) < w + repeat * t:
            return
        batches = [(marks[w + (r + 1) * t - 1] - marks[w + r * t - 1]) / t
                   for r in range(repeat)]
        sim = sph.Simulation.getCurrent()
        fm = sim.getFluidModel(0)
        n = fm.numActiveParticles()
        finite = all(v == v for i in range(n) for v in fm.getPosition(i))
        print("RESULT " + json.dumps({
            "s_per_step": statistics.median(batches), "particles": n,
            "boundary": sim.getBoundaryModel(0).numberOfParticles(),
            "finite": finite}), flush=True)
        os._exit(0)

    base.setTimeStepCB(on_step)
    base.run()
    os._exit(1)


# ---- parent: the cases, libsph's bench, the table --------------------------

def case_spec(name: str, repeat: int) -> dict:
    dim, cells, warmup, timed = CASES[name]
    dx = 1.0 / cells
    c = (STIFFNESS / RHO0) ** 0.5        # speed of sound, gamma = 1
    return {"dim": dim, "dx": dx, "dt": 0.4 * dx / c, "warmup": warmup,
            "timed": timed, "repeat": repeat}


def run_child(spec: dict, threads: int) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    with tempfile.TemporaryDirectory(prefix="splash-") as work:
        p = subprocess.run([sys.executable, os.path.abspath(__file__),
                            "--child", json.dumps(dict(spec, work=work))],
                           env=env, capture_output=True, text=True)
    for line in p.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    tail = (p.stdout + p.stderr)[-2000:]
    raise SystemExit(f"SPlisHSPlasH failed (rc {p.returncode}):\n{tail}")


def run_bench(bench: str, cases: list[str], threads: list[int],
              repeat: int) -> dict:
    """build/bench's rows for the cases, keyed (case, threads)."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "bench.csv")
        subprocess.run([bench, "--cases", ",".join(cases), "--threads",
                        ",".join(map(str, threads)), "--repeat",
                        str(repeat), "--csv", path], check=True,
                       stdout=subprocess.DEVNULL)
        with open(path) as f:
            return {(r["case"], int(r["threads"])): r
                    for r in csv.DictReader(f)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--bench", default=os.path.join(ROOT, "build", "bench"))
    ap.add_argument("--csv", default=os.path.join(
        ROOT, "build", "bench_splishsplash.csv"))
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(json.loads(args.child))
    threads = [int(t) for t in args.threads.split(",")]
    cases = args.cases.split(",")
    for c in cases:
        if c not in CASES:
            ap.error(f"unknown case {c!r} (cases: {', '.join(CASES)})")
    if not 1 <= args.repeat <= 15:
        ap.error("--repeat: 1 to 15")
    ours = run_bench(args.bench, cases, threads, args.repeat)
    rows = []
    print(f"M fluid particle-steps/s, median of {args.repeat} batches")
    print(f"{'case':<8}{'thr':>4}{'particles':>11}{'libsph':>9}"
          f"{'SPlisHSPlasH':>14}{'ratio':>8}")
    for c in cases:
        for t in threads:
            o = ours[(c, t)]
            s = run_child(case_spec(c, args.repeat), t)
            if not s["finite"] or s["particles"] != int(o["particles"]):
                raise SystemExit(f"{c}: SPlisHSPlasH's run does not match "
                                 f"(particles {s['particles']}, finite "
                                 f"{s['finite']})")
            mine = float(o["particle_steps_per_s"]) / 1e6
            theirs = s["particles"] / s["s_per_step"] / 1e6
            rows.append({"case": c, "threads": t,
                         "particles": s["particles"],
                         "libsph_mpps": f"{mine:.4g}",
                         "splishsplash_mpps": f"{theirs:.4g}",
                         "ratio": f"{mine / theirs:.3f}",
                         "splishsplash_boundary": s["boundary"]})
            print(f"{c:<8}{t:>4}{s['particles']:>11}{mine:>9.3g}"
                  f"{theirs:>14.3g}{mine / theirs:>7.2f}x", flush=True)
    os.makedirs(os.path.dirname(args.csv) or ".", exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0]))
        wr.writeheader()
        wr.writerows(rows)
    print(f"ratio: libsph / SPlisHSPlasH (above 1: libsph is faster); "
          f"wrote {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
