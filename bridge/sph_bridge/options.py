"""Argument types for the command lines of the bridge's tools (record,
sweep, render, bench): argparse refuses a value outside its range with the
option's name, before a tool creates a world or writes a file. The line
a tool prints when a file cannot be read or written. And whole-file
writes: a tool's output file appears complete or not at all."""

from __future__ import annotations

import argparse
import contextlib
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


def os_error(e: OSError, path=None) -> str:
    """The file and the reason of a failed read or write, for one line
    (the sph command's exit status for it is 1); path names the file when
    the error does not (a write deep in a library's buffered file)."""
    name = e.filename or path
    return f"{name}: {e.strerror or e}" if name else str(e)


@contextlib.contextmanager
def replaced(path):
    """Yields PATH.tmp to write in place of path, then renames it over path
    (as the sph command writes its files): a write that fails part way, a
    full disk say, leaves path as it was and no .tmp behind, and the error
    goes on to the caller, naming path if it named no file."""
    path = os.fspath(path)
    tmp = path + ".tmp"
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException as e:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        if isinstance(e, OSError) and not e.filename:
            e.filename = path    # a write into an open file names none
        raise
