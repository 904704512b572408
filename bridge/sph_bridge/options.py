"""Argument types for the command lines of the bridge's tools (record,
sweep, render, bench): argparse refuses a value outside its range with the
option's name, before a tool creates a world or writes a file. And the
line a tool prints when a file cannot be read or written."""

from __future__ import annotations

import argparse
import errno
import math
import os
import tempfile


def _number(kind, text: str, what: str, low: float, high: float = math.inf,
            above: bool = False):
    """text as kind, finite and in [low, high] (or (low, high] when
    above), else ArgumentTypeError with what the option expects."""
    try:
        value = kind(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and low <= value <= high and
            not (above and value == low)):
        raise argparse.ArgumentTypeError(f"expected {what}, got '{text}'")
    return value


def count(text: str) -> int:
    """A whole number >= 0 (--steps)."""
    return _number(int, text, "a whole number >= 0", 0)


def positive_count(text: str) -> int:
    """A whole number >= 1 (--every)."""
    return _number(int, text, "a whole number >= 1", 1)


def threads(text: str) -> int:
    """OpenMP threads: 0 for the scene's or OpenMP's default, up to 4096
    (the library's bound, as the sph command's)."""
    return _number(int, text, "a thread count from 0 (default) to 4096", 0,
                   4096)


def time_s(text: str) -> float:
    """A finite time in seconds, >= 0 (--end-time)."""
    return _number(float, text, "a time >= 0 in s", 0.0)


def positive(text: str) -> float:
    """A finite number > 0 (--size)."""
    return _number(float, text, "a number > 0", 0.0, above=True)


def sizes(text: str) -> list:
    """Comma-separated finite numbers > 0 (the bench's --sizes)."""
    try:
        return [positive(s) for s in text.split(",")]
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"expected numbers > 0 separated by commas, got '{text}'") \
            from None


def writable_file(text: str) -> str:
    """A file path in a folder that takes a new file (--csv): tried with
    a temporary file, before a run whose figures would be lost at the end."""
    try:
        if os.path.isdir(text):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR))
        with tempfile.TemporaryFile(dir=os.path.dirname(text) or "."):
            pass
    except OSError as e:
        raise argparse.ArgumentTypeError(
            f"cannot write '{text}': {e.strerror}") from None
    return text


def os_error(e: OSError) -> str:
    """The file and the reason of a failed read or write, for one line
    (the sph command's exit status for it is 1)."""
    return f"{e.filename}: {e.strerror}" if e.filename else str(e)
