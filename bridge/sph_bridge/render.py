"""Pictures of particles: the VTK frames of a run, or a live world, as PNG
images coloured by density, pressure or speed with a colour bar (like the
reference report's Fig. 4.1-4.3), optionally as an animated GIF.

    python -m sph_bridge.render out/dam_break_2d [--field speed]
        [--frames last|all|0,10,20] [--out DIR] [--gif] [--size 8]

3-D frames are drawn as a projection on the x-y plane.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

from . import options

FIELDS = ("density", "pressure", "speed")


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_png(fig, path, dpi=None) -> None:
    """fig as a PNG at path, whole or not at all (options.replaced); closes
    fig either way. dpi None: matplotlib's savefig.dpi."""
    try:
        with options.replaced(path) as tmp:
            fig.savefig(tmp, format="png", dpi=dpi)
    finally:
        _plt().close(fig)


def _values(arrays: dict, field: str) -> np.ndarray:
    if field == "speed":
        return np.linalg.norm(arrays["velocity"], axis=1)
    return arrays[field]


def draw(fluid: dict, boundary: dict | None, field: str, title: str,
         path, size: float = 8.0, limits=None, dpi: int = 110) -> None:
    """One picture: fluid points coloured by field, boundary in grey.
    fluid/boundary hold 'points' (n, 3) and the point fields."""
    plt = _plt()
    pts = fluid["points"]
    allpts = pts if boundary is None else np.vstack([pts, boundary["points"]])
    lo, hi = allpts[:, :2].min(0), allpts[:, :2].max(0)
    span = np.maximum(hi - lo, 1e-12)
    fig, ax = plt.subplots(figsize=(size, size * span[1] / span[0] * 0.9 + 0.8))
    # marker area so that neighbouring particles about touch
    n_side = max(1.0, np.sqrt(len(allpts)))
    s = max(0.2, (72.0 * size / n_side) ** 2 * 0.25)
    if boundary is not None and len(boundary["points"]):
        b = boundary["points"]
        ax.scatter(b[:, 0], b[:, 1], s=s, c="0.55", marker="s", lw=0)
    v = _values(fluid, field)
    vmin, vmax = limits if limits else (float(v.min()), float(v.max()))
    sc = ax.scatter(pts[:, 0], pts[:, 1], s=s, c=v, cmap="viridis", lw=0,
                    vmin=vmin, vmax=vmax)
    units = {"density": "kg/m^3", "pressure": "Pa", "speed": "m/s"}[field]
    fig.colorbar(sc, ax=ax, label=f"{field} [{units}]", shrink=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - 0.01 * span[0], hi[0] + 0.01 * span[0])
    ax.set_ylim(lo[1] - 0.01 * span[1], hi[1] + 0.01 * span[1])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    fig.tight_layout()
    save_png(fig, path, dpi)


def render_world(world, path, field: str = "density", title: str | None = None,
                 size: float = 8.0) -> None:
    """A picture of a live sph_bridge.binding.World."""
    from .binding import BOUNDARY
    fluid = {"points": world.positions(), "velocity": world.velocities(),
             "density": world.densities(), "pressure": world.pressures()}
    boundary = {"points": world.positions(BOUNDARY)}
    draw(fluid, boundary, field,
         title or f"t = {world.time:.4f} s, {world.fluid_count} particles",
         path, size)


def _chosen(which: str, count: int) -> list[int]:
    """Frame numbers of `which` (last, all, or "0,10,20") in a series of
    count frames; ValueError names what is wrong."""
    if which == "last":
        return [count - 1]
    if which == "all":
        return list(range(count))
    try:
        chosen = [int(i) for i in which.split(",")]
    except ValueError:
        raise ValueError(f"--frames: expected last, all or frame numbers "
                         f"like 0,10,20, got '{which}'") from None
    for i in chosen:
        if not 0 <= i < count:
            raise ValueError(f"--frames: no frame {i}: the run has frames "
                             f"0 to {count - 1}")
    return chosen


def render_run(directory, field: str = "density", which: str = "last",
               out=None, gif: bool = False, size: float = 8.0) -> list:
    """Pictures of a run's frames; returns the files written."""
    from .vtk import frames, read_pvd, read_vtp
    directory = pathlib.Path(directory)
    if not (directory / "particles.pvd").is_file():
        raise ValueError(f"{directory}: no particles.pvd (not an output "
                         "directory of ./sph)")
    series = frames(directory)
    if not series:
        raise ValueError(f"{directory}: no frames")
    chosen = _chosen(which, len(series))
    out = pathlib.Path(out) if out else directory / "png"
    if out.suffix.lower() in (".png", ".gif", ".jpg", ".jpeg"):
        raise ValueError(f"--out {out}: a directory for the pictures "
                         f"(named {field}_NNNNNN.png inside it), not a "
                         "picture's name")
    out.mkdir(parents=True, exist_ok=True)
    # the boundary is part 1 of the series: boundary.vtp at every time, or
    # (dynamic walls, moving obstacles) a frame of its own beside each
    walls = [f for _, part, f in read_pvd(directory / "particles.pvd")
             if part == 1]
    data = [(series[i][0], read_vtp(series[i][1])) for i in chosen]
    bounds = [read_vtp(walls[i if len(walls) == len(series) else 0])
              if walls else None for i in chosen]
    # one colour scale for all pictures of a run
    allv = np.concatenate([_values(d, field) for _, d in data])
    limits = (float(np.percentile(allv, 1)), float(np.percentile(allv, 99)))
    if limits[0] == limits[1]:
        limits = (limits[0] - 1, limits[1] + 1)
    written = []
    for (t, d), i, boundary in zip(data, chosen, bounds):
        p = out / f"{field}_{i:06d}.png"
        draw(d, boundary, field, f"{directory.name}: t = {t:.4f} s", p, size,
             limits)
        written.append(p)
    if gif and len(written) > 1:
        from PIL import Image
        imgs = [Image.open(p).convert("P", palette=Image.ADAPTIVE)
                for p in written]
        g = out / f"{field}.gif"
        with options.replaced(g) as tmp:
            imgs[0].save(tmp, format="GIF", save_all=True,
                         append_images=imgs[1:], duration=80, loop=0)
        written.append(g)
    return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sph_bridge.render",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="output directory of ./sph (has particles.pvd)")
    ap.add_argument("--field", choices=FIELDS, default="density")
    ap.add_argument("--frames", default="last",
                    help="last, all, or frame numbers like 0,10,20")
    ap.add_argument("--out", help="directory for the pictures (RUN/png)")
    ap.add_argument("--gif", action="store_true", help="also an animation")
    ap.add_argument("--size", type=options.positive, default=8.0,
                    help="width [inch]")
    a = ap.parse_args(argv)
    try:
        written = render_run(a.run, a.field, a.frames, a.out, a.gif, a.size)
    except ValueError as e:
        print(f"render: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"render: {options.os_error(e)}", file=sys.stderr)
        return 1
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
