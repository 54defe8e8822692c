#!/usr/bin/env bash
# Per-pass GPU times of forward_plus and deferred at 1920x1080 on whatever adapter wgpu
# finds, for a machine with a real GPU. One call builds, renders and times: each graph on
# each shipped scene, 9 frames, each pass's median over the 8 after the first. GTAO's four
# passes are summed at the end, beside the 0.56 ms XeGTAO reports at 1080p on an RTX 2060.
# Ours runs at half resolution with 3 slices and 6 steps; compare presets before the times.
#
#   bash scripts/gpu_timings.sh [WIDTHxHEIGHT] > timings.txt
set -euo pipefail
cd "$(dirname "$0")/.."
size="${1:-1920x1080}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/kiln-xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
cargo build --release --locked -p kiln-cli
out="$(mktemp -d)"
for graph in forward_plus deferred; do
    for scene in courtyard helmets many_lights; do
        echo "== $graph on $scene at $size"
        ./target/release/kiln render "graphs/$graph.graph.ron" "assets/scenes/$scene.scene.ron" \
            -o "$out/$graph-$scene.png" --size "$size" --frames 9 | tee "$out/$graph-$scene.txt"
        awk '/^gtao/ { sum += $2 } END { printf "GTAO, all four passes: %.3f ms (XeGTAO at 1080p on an RTX 2060: 0.56 ms)\n", sum }' \
            "$out/$graph-$scene.txt"
    done
done
