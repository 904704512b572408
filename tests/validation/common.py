"""Shared pieces of the validation cases: results, paths, plotting."""

from __future__ import annotations

import dataclasses
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
VSCENES = ROOT / "tests" / "validation" / "scenes"
DATA = ROOT / "tests" / "validation" / "data"   # copied from shared/data
sys.path.insert(0, str(ROOT / "bridge"))

from sph_bridge.render import save_png  # noqa: E402
from sph_bridge.binding import BOUNDARY, FLUID, UnstableError, World  # noqa: E402,F401

G = 9.81


@dataclasses.dataclass
class Result:
    """One pass/fail line: a figure against its threshold."""
    case: str
    figure: str
    value: float
    threshold: str
    passed: bool | None  # None: reported only
    fmt: str = "{:.4g}"

    def line(self) -> str:
        verdict = {True: "PASS", False: "FAIL", None: "info"}[self.passed]
        return (f"{self.case:<13} {self.figure:<46} "
                f"{self.fmt.format(self.value):>11}  {self.threshold:<22} "
                f"{verdict}")


@dataclasses.dataclass
class Section:
    """A case's part of the report: results, markdown text, plots."""
    title: str
    results: list
    text: str
    plots: list


def plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as p
    p.rcParams.update({"figure.dpi": 110, "font.size": 9})
    return p


def finish(fig, ax, path, title, xlabel, ylabel, legend=True):
    """Labels, grid and legend of a one-panel plot, saved to path."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    save(fig, path)


def save(fig, path):
    """fig as a PNG at path, whole or not at all; closes fig."""
    save_png(fig, path)


def linear_fit(x, y):
    """Least-squares slope and intercept."""
    import numpy as np
    A = np.vstack([x, np.ones_like(x)]).T
    (m, c), *_ = np.linalg.lstsq(A, y, rcond=None)
    return float(m), float(c)
