#!/bin/sh
# Installs the Debian packages a make target needs, if any are missing.
# Usage: scripts/deps.sh GROUP...   (groups: tools check compare sanitize fuzz browser)
# As root it runs apt-get; otherwise it uses sudo when sudo works without a
# password; otherwise it prints the exact command to run and exits 1.
set -eu

pkgs=""
for group in "$@"; do
    case "$group" in
    tools)    pkgs="$pkgs pkg-config libopenexr-dev libopencv-dev nlohmann-json3-dev" ;;
    compare)  pkgs="$pkgs pkg-config libopenexr-dev libopencv-dev nlohmann-json3-dev povray povray-includes gnuplot-nox parallel" ;;
    check)    pkgs="$pkgs pkg-config libopenexr-dev libopencv-dev nlohmann-json3-dev povray povray-includes gnuplot-nox parallel libcgal-dev libgmp-dev libmpfr-dev clang python3 binutils" ;;
    sanitize) pkgs="$pkgs clang libclang-rt-14-dev" ;;
    fuzz)     pkgs="$pkgs clang libclang-rt-14-dev" ;;
    browser)  pkgs="$pkgs chromium" ;;
    *) echo "deps.sh: unknown group '$group' (tools, check, compare, sanitize, fuzz, browser)" >&2; exit 2 ;;
    esac
done

missing=""
for p in $pkgs; do
    case " $missing " in *" $p "*) continue ;; esac
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
[ -z "$missing" ] && exit 0

cmd="apt-get install -y --no-install-recommends$missing"
echo "deps.sh: installing$missing" >&2
if [ "$(id -u)" = 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >&2 || true
    # shellcheck disable=SC2086
    apt-get install -y -qq --no-install-recommends $missing >&2
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo -n env DEBIAN_FRONTEND=noninteractive apt-get update -qq >&2 || true
    # shellcheck disable=SC2086
    sudo -n env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >&2
else
    echo "deps.sh: these Debian packages are needed:$missing" >&2
    echo "deps.sh: run as root:  sudo $cmd" >&2
    exit 1
fi
