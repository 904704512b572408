"""`make install` as a C developer uses it: the command, the header, both
libraries and a pkg-config file under PREFIX (and DESTDIR), a program
built with the .pc's flags against the installed shared library (which
names its major version, libsph.so.1) and against the static one."""

import os
import pathlib
import re
import shutil
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]

APP = r"""
#include <stdio.h>
#include "sph.h"
int main(void)
{
    sph_world_def def = sph_default_world_def();
    sph_world *w = NULL;
    int ok;
    def.scene_path = "scenes/hydrostatic_2d.ini";
    ok = sph_world_create(&def, &w) == SPH_OK && sph_world_step(w) == SPH_OK;
    printf("%s %d %lld\n", sph_version_string(), ok,
           (long long)sph_world_count(w, SPH_FLUID));
    sph_world_destroy(w);
    return ok ? 0 : 1;
}
"""


def version():
    m = re.search(r'#define SPH_VERSION_STRING "(.*)"',
                  (ROOT / "include" / "sph.h").read_text())
    return m.group(1)


def install(prefix, destdir=None):
    args = ["make", "-s", "install", f"PREFIX={prefix}"]
    if destdir:
        args.append(f"DESTDIR={destdir}")
    subprocess.run(args, cwd=ROOT, check=True, capture_output=True)


def pc_fields(path):
    """The .pc file's fields with its variables put in, as pkg-config
    does (so the test needs no pkg-config)."""
    variables, fields = {}, {}
    for line in path.read_text().splitlines():
        def expand(s):
            return re.sub(r"\$\{(\w+)\}", lambda m: variables[m.group(1)], s)
        if m := re.fullmatch(r"(\w+)=(.*)", line):
            variables[m.group(1)] = expand(m.group(2))
        elif m := re.fullmatch(r"([\w.]+): (.*)", line):
            fields[m.group(1)] = expand(m.group(2))
    return fields


def test_install_tree_and_programs(tmp_path):
    prefix = tmp_path / "prefix"
    install(prefix)
    v, major = version(), version().split(".")[0]
    lib = prefix / "lib"
    assert (prefix / "include" / "sph.h").read_bytes() == \
        (ROOT / "include" / "sph.h").read_bytes()
    assert (lib / "libsph.a").is_file()
    assert (lib / f"libsph.so.{v}").is_file()
    assert os.readlink(lib / f"libsph.so.{major}") == f"libsph.so.{v}"
    assert os.readlink(lib / "libsph.so") == f"libsph.so.{major}"
    out = subprocess.run([str(prefix / "bin" / "sph"), "--version"],
                         check=True, capture_output=True, text=True).stdout
    assert f"libsph {v}" in out

    pc = pc_fields(lib / "pkgconfig" / "libsph.pc")
    assert pc["Name"] == "libsph" and pc["Version"] == v
    assert pc["Cflags"] == f"-I{prefix}/include"
    assert pc["Libs"] == f"-L{lib} -lsph"
    if shutil.which("pkg-config"):
        env = dict(os.environ, PKG_CONFIG_PATH=str(lib / "pkgconfig"))
        got = subprocess.run(["pkg-config", "--cflags", "--libs", "libsph"],
                             env=env, check=True, capture_output=True,
                             text=True).stdout.split()
        assert got == (pc["Cflags"] + " " + pc["Libs"]).split()

    (tmp_path / "app.c").write_text(APP)
    cc = os.environ.get("CC", "cc")
    shared, static = tmp_path / "app_shared", tmp_path / "app_static"
    subprocess.run([cc, "-std=c99", "-Wall", "-Werror", str(tmp_path / "app.c"),
                    *pc["Cflags"].split(), *pc["Libs"].split(), "-o",
                    str(shared)], check=True)
    subprocess.run([cc, "-std=c99", "-Wall", "-Werror", str(tmp_path / "app.c"),
                    *pc["Cflags"].split(), str(lib / "libsph.a"),
                    *pc["Libs.private"].split(), "-o", str(static)],
                   check=True)
    # the hydrostatic column: 20 x 40 = 800 fluid particles
    env = dict(os.environ, LD_LIBRARY_PATH=str(lib))
    for prog, e in ((shared, env), (static, None)):
        out = subprocess.run([str(prog)], cwd=ROOT, env=e, check=True,
                             capture_output=True, text=True).stdout
        assert out == f"{v} 1 800\n"
    # the shared program loads libsph.so.1 and finds none without the path
    bare = dict(os.environ)
    bare.pop("LD_LIBRARY_PATH", None)
    run = subprocess.run([str(shared)], cwd=ROOT, env=bare,
                         capture_output=True, text=True)
    assert run.returncode != 0 and f"libsph.so.{major}" in run.stderr


def test_install_destdir(tmp_path):
    """A package build: files staged under DESTDIR, the .pc naming the
    final PREFIX."""
    install("/usr", destdir=tmp_path / "stage")
    staged = tmp_path / "stage" / "usr"
    assert (staged / "bin" / "sph").is_file()
    pc = pc_fields(staged / "lib" / "pkgconfig" / "libsph.pc")
    assert pc["Cflags"] == "-I/usr/include"
    assert pc["Libs"] == "-L/usr/lib -lsph"
