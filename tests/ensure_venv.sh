#!/bin/sh
# ensure_venv.sh PYTHON VENV REQUIREMENTS... - a virtual environment with
# the pinned Python packages; installs Debian's python3-venv if venv is
# missing (as root or through sudo).
set -e
py=$1; venv=$2; shift 2
if ! "$py" -m venv --help >/dev/null 2>&1 || ! "$py" -c 'import ensurepip' 2>/dev/null; then
    echo "python venv is missing: installing python3-venv" >&2
    if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
    $SUDO apt-get update -qq >&2 && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq python3-venv >&2 || {
        echo "install python3-venv (Debian/Ubuntu) and rerun" >&2; exit 1; }
fi
rm -rf "$venv"
"$py" -m venv "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check --upgrade pip >/dev/null
args=
for r in "$@"; do args="$args -r $r"; done
"$venv/bin/python" -m pip install -q --disable-pip-version-check $args
# the repository's bridge/ on the path: python -m sph_bridge.* from anywhere
site=$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
(cd "$(dirname "$0")/../bridge" && pwd) > "$site/sph_bridge_repo.pth"
