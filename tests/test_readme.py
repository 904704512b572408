"""The README's embedding example, as a C developer would take it: the C
block of "Embedding (C)" compiled with the command beside it, from the
repository root, against the library make built."""

import pathlib
import re
import shlex
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]


def example():
    """The section's C source and its compile command."""
    text = (ROOT / "README.md").read_text()
    section = text.split("## Embedding (C)", 1)[1].split("\n## ", 1)[0]
    source = re.search(r"```c\n(.*?)```", section, re.S).group(1)
    command = re.search(r"^    (cc .*)$", section, re.M).group(1)
    return source, command


def test_readme_embedding_example(tmp_path):
    """It builds without warnings, runs, and prints the time and density
    error of the hydrostatic column after 1000 steps: the floor's
    compression is about the state equation's rho0 g H / k = 1000 * 9.81 *
    0.2 / 2e5 = 0.98 % (scenes/hydrostatic_2d.ini); early in the settling
    it may overshoot, never by a factor of 3."""
    source, command = example()
    (tmp_path / "app.c").write_text(source)
    args = shlex.split(command)
    args = [str(tmp_path / "app.c") if a == "app.c" else a for a in args]
    args += ["-Wall", "-Werror", "-o", str(tmp_path / "app")]
    subprocess.run(args, cwd=ROOT, check=True)
    out = subprocess.run([str(tmp_path / "app")], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    m = re.fullmatch(r"t = (\S+) s, max density error (\S+) %\n", out)
    assert m, out
    t, err = float(m.group(1)), float(m.group(2)) / 100
    assert t > 0
    static = 1000 * 9.81 * 0.2 / 2e5
    assert static / 3 < err < 3 * static, err
