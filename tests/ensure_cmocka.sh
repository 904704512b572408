#!/bin/sh
# Makes sure the cmocka headers and library are there; installs Debian's
# libcmocka-dev when they are not (as root, or through sudo).
check() {
    printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <cmocka.h>\nint main(void){return 0;}\n' |
        ${CC:-cc} -x c - -o /dev/null $(pkg-config --cflags --libs cmocka 2>/dev/null || echo -lcmocka) 2>/dev/null
}
check && exit 0
echo "cmocka is missing: installing libcmocka-dev (Debian/Ubuntu)" >&2
if [ "$(id -u)" = 0 ]; then SUDO=; elif command -v sudo >/dev/null 2>&1; then SUDO=sudo; else SUDO=none; fi
if [ "$SUDO" != none ] && command -v apt-get >/dev/null 2>&1; then
    $SUDO apt-get update -qq >&2 && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libcmocka-dev >&2
fi
check && exit 0
echo "cmocka could not be installed. Install it and rerun 'make test':" >&2
echo "  Debian/Ubuntu: sudo apt-get install libcmocka-dev" >&2
echo "  Fedora: sudo dnf install libcmocka-devel    macOS: brew install cmocka" >&2
exit 1
