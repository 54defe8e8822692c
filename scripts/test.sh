#!/usr/bin/env bash
# Installs what the tests need on a fresh Debian/Ubuntu machine when it is missing, then
# runs the whole workspace's tests.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
command -v cc >/dev/null 2>&1 || need_apt+=(build-essential)
command -v dot >/dev/null 2>&1 || need_apt+=(graphviz)
command -v curl >/dev/null 2>&1 || need_apt+=(curl ca-certificates)
# The GPU tests run on Mesa's software Vulkan driver (lavapipe) when no GPU is present.
ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1 || need_apt+=(mesa-vulkan-drivers)
# The editor's window test runs under a virtual X server; winit loads libxkbcommon-x11.
command -v Xvfb >/dev/null 2>&1 || need_apt+=(xvfb)
ldconfig -p | grep -q libxkbcommon-x11.so.0 || need_apt+=(libxkbcommon-x11-0)
if [ ${#need_apt[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${need_apt[@]}"
fi
if ! command -v cargo >/dev/null 2>&1; then
    if [ -x "$HOME/.cargo/bin/cargo" ]; then
        export PATH="$HOME/.cargo/bin:$PATH"
    else
        curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal
        export PATH="$HOME/.cargo/bin:$PATH"
    fi
fi

# The Vulkan loader wants a runtime directory; CI machines may not have one.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/kiln-xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"

# The editor's window test needs a display: start a virtual one when there is none.
if [ -z "${DISPLAY:-}" ]; then
    display=":$((90 + RANDOM % 9))"
    Xvfb "$display" -screen 0 1600x900x24 -nolisten tcp >/dev/null 2>&1 &
    xvfb_pid=$!
    trap 'kill $xvfb_pid 2>/dev/null || true' EXIT
    export DISPLAY="$display"
    for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${display#:}" ] && break; sleep 0.1; done
fi

# A clean build gains nothing from incremental state, which would double what it writes.
export CARGO_INCREMENTAL=0
cargo build --workspace --all-targets --locked
cargo test --workspace --locked
