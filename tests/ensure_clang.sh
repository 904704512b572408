#!/bin/sh
# Makes sure clang and its OpenMP runtime are there for the README's
# `make CC=clang`: installs Debian's clang and libomp-dev when they are
# not (as root, or through sudo). Exits 1 when they cannot be had, so the
# caller can skip the clang build rather than fail.
check() {
    printf '#include <omp.h>\nint main(void){return omp_get_max_threads() < 1;}\n' |
        clang -fopenmp -x c - -o /dev/null 2>/dev/null
}
check && exit 0
echo "clang or libomp-dev is missing: installing them (Debian/Ubuntu)" >&2
if [ "$(id -u)" = 0 ]; then SUDO=; elif command -v sudo >/dev/null 2>&1; then SUDO=sudo; else SUDO=none; fi
if [ "$SUDO" != none ] && command -v apt-get >/dev/null 2>&1; then
    $SUDO apt-get update -qq >&2 && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq clang libomp-dev >&2
fi
check && exit 0
echo "clang could not be installed: the clang build is skipped" >&2
exit 1
