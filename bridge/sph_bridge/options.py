"""Argument types for the command lines of the bridge's tools (record,
sweep, render): argparse refuses a value outside its range with the
option's name, before a tool creates a world or writes a file."""

from __future__ import annotations

import argparse
import math


def _number(kind, low: float, text: str, what: str):
    try:
        value = kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got '{text}'") \
            from None
    if not (math.isfinite(value) and value >= low):
        raise argparse.ArgumentTypeError(f"expected {what}, got '{text}'")
    return value


def count(text: str) -> int:
    """A whole number >= 0 (--steps)."""
    return _number(int, 0, text, "a whole number >= 0")


def positive_count(text: str) -> int:
    """A whole number >= 1 (--every)."""
    return _number(int, 1, text, "a whole number >= 1")


def threads(text: str) -> int:
    """OpenMP threads: 0 for the scene's or OpenMP's default, up to 4096
    (the library's bound, as the sph command's)."""
    n = _number(int, 0, text, "a thread count from 0 (default) to 4096")
    if n > 4096:
        raise argparse.ArgumentTypeError(
            f"expected a thread count from 0 (default) to 4096, got '{text}'")
    return n


def time_s(text: str) -> float:
    """A finite time in seconds, >= 0 (--end-time)."""
    return _number(float, 0.0, text, "a time >= 0 in s")


def positive(text: str) -> float:
    """A finite number > 0 (--size)."""
    value = _number(float, 0.0, text, "a number > 0")
    if value == 0:
        raise argparse.ArgumentTypeError(
            f"expected a number > 0, got '{text}'")
    return value
