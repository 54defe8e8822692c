#!/usr/bin/env bash
# The main job: validate every shipped graph, then compile the default graph and print
# its plan.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
fi
cargo build --release --locked -p kiln-cli
./target/release/kiln validate graphs/
./target/release/kiln compile graphs/forward_plus.graph.ron --size 1920x1080 "$@"
