#!/bin/bash
# Instructions each compiler stage executes on one compile, counted by callgrind, and the
# exponent between consecutive sizes: a figure the load on a shared machine cannot move.
# malloc's fast bins are off (`mxfast=0`): with them, the first large allocation pays for
# merging every small block freed before it, and that cost lands in whichever stage makes
# it (resolve, after parsing), not in the one that freed the blocks.
# Usage (from the repository root, after
# `cargo build --release -p kiln-graph --examples`):
#   crates/kiln-graph/benches/stage_instructions.sh CASE SIZE...
# (KILN_EXAMPLES names another folder of the built examples.)
# CASE is a `kiln_graph::shapes` name (`chain 1000 10000`) or `synthetic_MIX` with MIX one
# of `kiln_graph::synthetic::Mix::NAMES` or `none` (`synthetic_all 1000 10000`).
set -euo pipefail
bin=${KILN_EXAMPLES:-target/release/examples}
case=$1
shift
dir=$(mktemp -d)
stages="resolve::resolve extent::resolve_sizes validate::validate dispatch::resolve deps::build cull::cull schedule::schedule lifetimes::lifetimes usage::derive aliasing::alias aliasing::place_in_heap assemble"
declare -A prev
prev_n=
for n in "$@"; do
  if [[ $case == synthetic_* ]]; then
    "$bin/synth_graph" "$n" 42 0 "${case#synthetic_}" > "$dir/g.ron"
  else
    "$bin/synth_graph" "$case" "$n" > "$dir/g.ron"
  fi
  GLIBC_TUNABLES=glibc.malloc.mxfast=0 valgrind --tool=callgrind --callgrind-out-file="$dir/cg.out" "$bin/compile_loop" "$dir/g.ron" 1 > /dev/null 2>&1
  callgrind_annotate --inclusive=yes --threshold=100 "$dir/cg.out" > "$dir/annotated.txt" 2> /dev/null
  echo "$case, $n passes (instructions, exponent from the previous size)"
  for s in compile_timed $stages; do
    ir=$(grep -E "kiln_graph::compile::$s \[" "$dir/annotated.txt" | head -1 | awk '{print $1}' | tr -d , || true)
    ir=${ir:-0}
    exponent=
    if [[ -n $prev_n && ${prev[$s]:-0} -gt 0 && $ir -gt 0 ]]; then
      exponent=$(awk -v a="${prev[$s]}" -v b="$ir" -v m="$prev_n" -v n="$n" 'BEGIN { printf "%.2f", log(b / a) / log(n / m) }')
    fi
    printf "  %-22s %14s  %s\n" "$s" "$ir" "$exponent"
    prev[$s]=$ir
  done
  prev_n=$n
done
rm -r "$dir"
