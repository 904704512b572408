"""The README's examples as a reader would take them, from the repository
root: the C block of "Embedding (C)" compiled with the command beside it
against the library make built, and the Python block of "Python" run."""

import pathlib
import re
import shlex
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]


def section(title):
    """The README's text under the heading title."""
    text = (ROOT / "README.md").read_text()
    return text.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0]


def example():
    """The embedding section's C source and its compile command."""
    text = section("Embedding (C)")
    source = re.search(r"```c\n(.*?)```", text, re.S).group(1)
    command = re.search(r"^    (cc .*)$", text, re.M).group(1)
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


def test_readme_python_example(monkeypatch):
    """The bridge example runs and leaves what it names: the dam break's
    40 x 80 positions (x, y, z with z = 0 in 2-D) and densities near
    rho0 = 1000 (the
    column starts at rest at rho0; 100 steps of at most 1e-4 s do not
    compress it by 5 %)."""
    source = re.search(r"```python\n(.*?)```", section("Python"),
                       re.S).group(1)
    monkeypatch.chdir(ROOT)
    names = {}
    exec(compile(source, "README.md", "exec"), names)
    xyz, rho = names["xyz"], names["rho"]
    assert xyz.shape == (40 * 80, 3), xyz.shape
    assert not xyz[:, 2].any()
    assert abs(rho.mean() / 1000 - 1) < 0.05
