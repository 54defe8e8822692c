#!/usr/bin/env bash
# The main job: validate every shipped graph, print the plan of the default graph, and render
# it, forward_plus, on the courtyard scene to frame.png (on the GPU, or on Mesa's software
# Vulkan driver when there is none).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q mesa-vulkan-drivers
fi
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/kiln-xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
cargo build --release --locked -p kiln-cli
./target/release/kiln validate graphs/
./target/release/kiln compile graphs/forward_plus.graph.ron --size 1920x1080
./target/release/kiln render graphs/forward_plus.graph.ron assets/scenes/courtyard.scene.ron -o frame.png --size 1280x720 --frames 3 "$@"
