#!/usr/bin/env bash
# The shipped sweeps: each technique's quality settings against its error, with the Pareto
# front, written to docs/sweeps/NAME/ (sweep.csv, sweep.json, sweep.svg). Timings are
# lavapipe's unless a GPU is present; SIZE and FRAMES override the defaults, and ONLY (names
# separated by spaces, `ONLY="bloom ibl"`) runs some of them.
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
    if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $name "* ]]; then
        return
    fi
    echo "== $name"
    "$kiln" bench "$graph" "$scene" --size "$size" --frames "$frames" -o "docs/sweeps/$name" "$@"
}
# GTAO is compute passes, whose timestamps on lavapipe read fractions of a millisecond for
# seconds of work: its points cost the whole frame's wall time instead.
run gtao graphs/forward_plus.graph.ron "$courtyard" --sweep gtao.slices=1,2,4,8 --sweep gtao.steps=2,4,8,16 \
    --cost frame-wall
run shadows graphs/forward_plus.graph.ron "$courtyard" \
    --sweep 'shadows.cascades+@shadow_map.layers=1,2,3,4' \
    --sweep '@shadow_map.size=Fixed(512, 512),Fixed(1024, 1024),Fixed(2048, 2048)'
run clouds graphs/forward_plus.graph.ron crates/kiln-render/tests/data/clouds_below.scene.ron \
    --sweep clouds.steps=16,32,64,128 --sweep clouds.light_steps=2,3,6,12
run fog graphs/forward_plus.graph.ron docs/sweeps/foggy_courtyard.scene.ron \
    --sweep '@froxel_media.slices+@froxel_light.slices=16,32,64,128'
# Bloom levels: each graph ends the chain after L of its 5 levels, so the compiler culls
# the rest; the radius of every upsample is swept with them.
levels=$(printf 'docs/sweeps/bloom/levels_%s.graph.ron,' 1 2 3 4 5)
run bloom graphs/forward_plus.graph.ron "$courtyard" --sweep "graph=${levels%,}" \
    --sweep 'bloom_up_1.radius+bloom_up_2.radius+bloom_up_3.radius+bloom_up_4.radius=0.25,0.5,0.85'
# The IBL prefilter's GGX samples per texel (every level alike, and the default per-level
# counts between 32 and 64), against 1024: the cost is the prefilter's wall time on the GPU
# when the scene is built, not frame time.
run ibl graphs/forward_plus.graph.ron docs/sweeps/ibl_spheres.scene.ron \
    --sweep 'scene:environment.prefilter_samples=1,2,4,8,16,32,(16, 32, 48, 48, 48),64,128,1024'
