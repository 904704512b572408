"""Runs a scene over a list of values of one key and overlays a stats
column of every run (the report's chapter 5 studies).

    python -m sph_bridge.sweep scenes/slabs_2d.ini --key fluid.stiffness \\
        --values 2000,6000,10000 [--column avg_density_error] \\
        [--set section.key=value ...] [--steps N | --end-time T] \\
        [--out DIR] [--every N]

Writes DIR/sweep.csv (value, then the statistics of every row) and
DIR/sweep_COLUMN.png; a run that becomes unstable is kept up to that step
and marked in the CSV. A scene with obstacles adds the columns
obstacle_K_force_x, _y, _z and obstacle_K_torque_x, _y, _z (the fluid's
force on obstacle K and its torque about the origin, as the sph
command's stats.csv has them), which --column can plot.
"""

from __future__ import annotations

import argparse
import csv
import pathlib
import sys

from . import options
from .binding import SphError, Stats, UnstableError, World
from .render import save_png

COLUMNS = [name for name, _ in Stats._fields_
           if name not in ("momentum", "wall_force")]


def obstacle_columns(obstacles: int) -> list[str]:
    return [f"obstacle_{k}_{q}_{a}" for k in range(1, obstacles + 1)
            for q in ("force", "torque") for a in "xyz"]


def row(w) -> dict:
    """A world's statistics and the force and torque on each of its
    obstacles (stats.csv's columns)."""
    r = w.stats().as_dict()
    for k in range(1, w.body_count):
        for q, v in zip(("force", "torque"), w.body_wrench(k)):
            for a, x in zip("xyz", v):
                r[f"obstacle_{k}_{q}_{a}"] = float(x)
    return r


def run_one(scene, key: str, value: str, sets=(), steps=None, end_time=None,
            every: int = 1, threads: int = 0) -> tuple[list[dict], str]:
    """Rows of statistics of one run, and 'ok' or 'unstable at step N'."""
    w = World(scene, overrides=list(sets) + [f"{key}={value}"],
              threads=threads)
    t_end = end_time if end_time is not None else w.number("simulation.end_time")
    rows, status = [], "ok"
    try:
        rows.append(row(w))
        while (steps is None and w.time < t_end * (1 - 1e-12)) or \
                (steps is not None and w.step_count < steps):
            w.step()
            if w.step_count % every == 0:
                rows.append(row(w))
    except UnstableError:
        status = f"unstable at step {w.step_count}"
        rows.append(row(w))
    finally:
        w.close()
    return rows, status


def sweep(scene, key: str, values, column: str = "avg_density_error",
          sets=(), steps=None, end_time=None, out="out/sweep", every=1,
          threads: int = 0, title: str | None = None):
    """Runs every value; writes the CSV and the overlay plot; returns
    {value: (rows, status)} and the files written. A column the scene
    does not have, or every < 1, raises ValueError before anything runs."""
    if every < 1:
        raise ValueError(f"every: expected >= 1 steps, got {every}")
    with World(scene, overrides=list(sets)) as w:
        columns = COLUMNS + obstacle_columns(w.body_count - 1)
    if column not in columns:
        raise ValueError(f"--column: '{column}' is not one of "
                         f"{', '.join(columns)}")
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    for v in values:
        results[v] = run_one(scene, key, v, sets, steps, end_time, every,
                             threads)
    csv_path = out / "sweep.csv"
    with options.replaced(csv_path) as tmp, open(tmp, "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow([key, "status"] + columns)
        for v, (rows, status) in results.items():
            for r in rows:
                wr.writerow([v, status] + [r[c] for c in columns])
    png = out / f"sweep_{column}.png"
    plot(results, key, column, png, title)
    return results, [csv_path, png]


def plot(results, key, column, path, title=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for v, (rows, status) in results.items():
        t = [r["time"] for r in rows]
        y = [r[column] for r in rows]
        label = f"{key.split('.')[-1]} = {v}" + ("" if status == "ok"
                                                   else f" ({status})")
        ax.plot(t, y, label=label, lw=1.2)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(column)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    save_png(fig, path, 110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sph_bridge.sweep",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("scene")
    ap.add_argument("--key", required=True, help="section.key to vary")
    ap.add_argument("--values", required=True,
                    help="comma-separated values (--values=-1,2 when the "
                    "first starts with a minus)")
    ap.add_argument("--column", default="avg_density_error",
                    help=f"one of {', '.join(COLUMNS)}, or with obstacles "
                    "obstacle_K_force_x, _y, _z, obstacle_K_torque_x, _y, "
                    "_z")
    ap.add_argument("--set", action="append", default=[], dest="sets",
                    metavar="SECTION.KEY=VALUE")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--steps", type=options.count)
    g.add_argument("--end-time", type=options.time_s)
    ap.add_argument("--every", type=options.positive_count, default=1,
                    help="rows every N steps")
    ap.add_argument("--out", default="out/sweep")
    ap.add_argument("--threads", type=options.threads, default=0)
    a = ap.parse_args(argv)
    try:
        results, files = sweep(a.scene, a.key, a.values.split(","),
                               a.column, a.sets, a.steps, a.end_time, a.out,
                               a.every, a.threads)
    except (ValueError, SphError) as e:
        print(f"sweep: {getattr(e, 'message', e)}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"sweep: {options.os_error(e)}", file=sys.stderr)
        return 1
    for v, (rows, status) in results.items():
        print(f"{a.key}={v}: {len(rows)} rows, {status}")
    for f in files:
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
