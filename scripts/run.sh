#!/usr/bin/env bash
# The main job: the editor on the default graph (forward_plus) and scene (the courtyard).
# With no display it says how to run the editor under Xvfb, and does the headless job
# instead: validate every shipped graph, print the plan of forward_plus, and render it on
# the courtyard to frame.png (on the GPU, or on Mesa's software Vulkan driver).
set -euo pipefail
cd "$(dirname "$0")/.."
need_apt=()
ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1 || need_apt+=(mesa-vulkan-drivers)
ldconfig -p | grep -q libxkbcommon-x11.so.0 || need_apt+=(libxkbcommon-x11-0)
if [ ${#need_apt[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${need_apt[@]}"
fi
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/kiln-xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
    cargo build --release --locked -p kiln-editor
    exec ./target/release/kiln-editor graphs/forward_plus.graph.ron assets/scenes/courtyard.scene.ron "$@"
fi
echo "No display: the editor needs one. To run it without a screen:" >&2
echo "  apt-get install -y xvfb && Xvfb :99 & DISPLAY=:99 bash scripts/run.sh" >&2
echo "Rendering headless instead." >&2
cargo build --release --locked -p kiln-cli
./target/release/kiln validate graphs/
./target/release/kiln compile graphs/forward_plus.graph.ron --size 1920x1080
./target/release/kiln render graphs/forward_plus.graph.ron assets/scenes/courtyard.scene.ron -o frame.png --size 1280x720 --frames 3 "$@"
