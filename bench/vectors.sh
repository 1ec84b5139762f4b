#!/usr/bin/env bash
# Issue 13's speed figure, measured in one run: the 1.1-million-point cow (`cloudrp synth
# cow`) sliced at eps 0.7 / min layer 0.1 as in slice_cases.sh, then `cloudrp vectors`
# with config/profiles/sim-laser.yaml on the job just written. The vectors' time (contour
# passes, hatches, exposure for every layer; reading and writing files apart) as a ratio
# to the slice time of the same run (load apart): the limit is 1 (hatching takes less than
# slicing). Also prints what was made and the energy figures.
#   bench/vectors.sh [OUT_DIR]      (default bench-out; CLOUDRP=path/to/cloudrp)
# Exits non-zero if the ratio misses its limit.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-bench-out}
CLOUDRP=${CLOUDRP:-build/cloudrp}
test -x "$CLOUDRP" || { echo "no $CLOUDRP: build first" >&2; exit 2; }
mkdir -p "$OUT"; export CLOUDRP_NO_PROGRESS=1

[ -s "$OUT/cow.ply" ] || "$CLOUDRP" synth cow -o "$OUT/cow.ply" >/dev/null
rc=0
"$CLOUDRP" slice "$OUT/cow.ply" -o "$OUT/cow.cli" --tol 0.7 --min-layer 0.1 \
  --report "$OUT/cow-slice.json" >"$OUT/cow-slice.out" 2>"$OUT/cow-slice.err" || rc=$?
[ "$rc" = 0 ] || [ "$rc" = 3 ] || { echo "slice failed ($rc)"; cat "$OUT/cow-slice.err"; exit 1; }
"$CLOUDRP" vectors "$OUT/cow.cli" --profile config/profiles/sim-laser.yaml -o "$OUT/cow-vectors.cli" \
  --json >"$OUT/cow-vectors.json"
/usr/bin/python3 - "$OUT/cow-slice.json" "$OUT/cow-vectors.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); v = json.load(open(sys.argv[2]))
t = s["times_s"]; slice_s = t["total"] - t["load"]; vec_s = v["times_s"]["vectors"]
print(f"cow: {s['cloud']['points']} points, {v['layers']} layers; slice {slice_s:.2f} s (load {t['load']:.2f} s apart)")
print(f"vectors: {v['hatch_mm']:.0f} mm of hatches, {v['contour_mm']:.0f} mm of contours, {v['jump_mm']:.0f} mm of jumps, "
      f"scan time {v['scan_s']:.0f} s; {v['thin_pieces']} thin pieces kept as a centre pass, {v['lost_pieces']} lost; "
      f"{v['unreached']} layers beyond the laser's limits")
print(f"vectors {vec_s:.2f} s (read {v['times_s']['read']:.2f} s, write {v['times_s']['write']:.2f} s apart)")
ratio = vec_s / slice_s
print(f"vectors / slice = {ratio:.3f}  (limit 1)")
print("PASS" if ratio < 1 else "FAIL")
sys.exit(0 if ratio < 1 else 1)
PY
