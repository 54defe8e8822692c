#!/usr/bin/env bash
# The shipped sweeps: each technique's quality settings against its error, with the Pareto
# front, written to docs/sweeps/NAME/ (sweep.csv, sweep.json, sweep.svg). Timings are
# lavapipe's unless a GPU is present; SIZE and FRAMES override the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
size=${SIZE:-640x360}
frames=${FRAMES:-6}
cargo build --release -q -p kiln-cli
kiln=target/release/kiln
courtyard=assets/scenes/courtyard.scene.ron
run() {
    local name=$1 graph=$2 scene=$3
    shift 3
    echo "== $name"
    "$kiln" bench "$graph" "$scene" --size "$size" --frames "$frames" -o "docs/sweeps/$name" "$@"
}
run gtao graphs/forward_plus.graph.ron "$courtyard" --sweep gtao.slices=1,2,3,4 --sweep gtao.steps=2,4,6,8
run shadows graphs/forward_plus.graph.ron "$courtyard" \
    --sweep 'shadows.cascades+@shadow_map.layers=1,2,3,4' \
    --sweep '@shadow_map.size=Fixed(512, 512),Fixed(1024, 1024),Fixed(2048, 2048)'
run clouds graphs/forward_plus.graph.ron crates/kiln-render/tests/data/clouds_below.scene.ron \
    --sweep clouds.steps=16,32,64,128 --sweep clouds.light_steps=2,3,6,12
run fog graphs/forward_plus.graph.ron docs/sweeps/foggy_courtyard.scene.ron \
    --sweep '@froxel_media.slices+@froxel_light.slices=16,32,64,128'
run bloom graphs/forward_plus.graph.ron "$courtyard" --sweep bloom_up_1.radius=0.25,0.5,0.85 --sweep bloom_down_1.karis=false,true
