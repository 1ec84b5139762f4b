#!/usr/bin/env bash
# WAS against ANSAS (thesis ch. 4's comparison, remade): the thesis's three clouds and
# our own, sliced with each method by the same search and measure; layers, vertices,
# both halves of the tolerance (scan -> part, part -> scan) and time per case, and a plot
# of both halves per layer for both methods per case (docs/results/compare-CASE.svg).
# Writes docs/results/compare-methods.md.
#   bench/compare_methods.sh [--out DIR]   (DIR: the clouds and stacks, default bench-out)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=bench-out
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=$2; shift 2 ;;
    *) echo "usage: $0 [--out DIR]" >&2; exit 2 ;;
  esac
done
CLOUDRP=${CLOUDRP:-build/cloudrp}
[ -x "$CLOUDRP" ] || { echo "build first: cmake --build build" >&2; exit 2; }
mkdir -p "$OUT" docs/results
export CLOUDRP_NO_PROGRESS=1
CASES=(
  "sphere       sphere        0       0.08 0.04"
  "four-spheres four-spheres  0       0.06 0.04"
  "trihedron    trihedron     0       0.05 0.04"
  "torus        torus         100000  0.06 0.04"
  "block        block         100000  0.06 0.04"
  "scan         scan          100000  0.15 0.05"
)
for row in "${CASES[@]}"; do
  read -r name synth points tol minl <<<"$row"
  cloud="$OUT/$name.ply"
  [ -s "$cloud" ] || "$CLOUDRP" synth "$synth" -o "$cloud" $([ "$points" != 0 ] && echo --points "$points") >/dev/null
  for m in was ansas; do
    "$CLOUDRP" slice "$cloud" -o "$OUT/$name-$m.cli" --tol "$tol" --min-layer "$minl" --method "$m" \
      --report "$OUT/$name-$m.json" >/dev/null 2>&1 || true
  done
done
/usr/bin/python3 bench/compare_methods.py "$OUT" docs/results "${CASES[@]}"
cat docs/results/compare-methods.md
