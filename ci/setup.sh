#!/usr/bin/env bash
# ci/setup.sh: install what the harness needs on a fresh Debian machine.
#
# Installs (only when missing): verilator (Debian's package, 5.006 on
# bookworm), zlib1g-dev (FST tracing), g++, cmake (builds Berkeley
# SoftFloat for the softfloat-sys crate), iverilog (second simulator) and
# yosys (synthesis checks) and fonts-dejavu-core (plot labels). Runs as root, or through sudo when available.
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
        echo "ci/setup.sh: not root and no sudo; install the packages below by hand" >&2
    fi
fi

need=()
command -v verilator >/dev/null 2>&1 || need+=(verilator)
command -v g++ >/dev/null 2>&1 || need+=(g++)
command -v cmake >/dev/null 2>&1 || need+=(cmake)
command -v iverilog >/dev/null 2>&1 || need+=(iverilog)
command -v yosys >/dev/null 2>&1 || need+=(yosys)
dpkg -s zlib1g-dev >/dev/null 2>&1 || need+=(zlib1g-dev)
# the bench-top plots render text with this font (harness/cli/src/plots.rs)
[ -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need+=(fonts-dejavu-core)

if [ "${#need[@]}" -gt 0 ]; then
    echo "ci/setup.sh: installing ${need[*]}"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi

ver="$(verilator --version | awk '{print $2}')"
case "$ver" in
    5.*) ;;
    *) echo "ci/setup.sh: Verilator 5.x required, found $ver" >&2; exit 1 ;;
esac
echo "ci/setup.sh: verilator $ver, $(iverilog -V 2>&1 | head -1), $(yosys -V)"
