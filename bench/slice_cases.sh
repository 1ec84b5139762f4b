#!/usr/bin/env bash
# The slicer's acceptance figures (issues "WAS adaptive slicing" and "the part within ε
# of the scan, both ways"), measured in one run: both halves of the tolerance,
# the thesis's three clouds at their full density, our harder cases, and the toy-cow-
# scale cloud (1.1 million points) for speed and memory, the latter as a ratio to what
# `cloudrp info` takes to load the same file in the same run.
#   bench/slice_cases.sh [--method was|ansas] [--out DIR]
# Prints one table; exits non-zero if any case misses its limit. Needs build/cloudrp.
set -euo pipefail
cd "$(dirname "$0")/.."
METHOD=was
OUT=bench-out
while [ $# -gt 0 ]; do
  case "$1" in
    --method) METHOD=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    *) echo "usage: $0 [--method was|ansas] [--out DIR]" >&2; exit 2 ;;
  esac
done
CLOUDRP=${CLOUDRP:-build/cloudrp}
[ -x "$CLOUDRP" ] || { echo "build first: cmake --build build" >&2; exit 2; }
mkdir -p "$OUT"
export CLOUDRP_NO_PROGRESS=1

# name  synth-name  points  tol  min-layer  max-layers (0: no limit)
CASES=(
  "sphere       sphere        0       0.08 0.04 16"
  "four-spheres four-spheres  0       0.06 0.04 40"
  "trihedron    trihedron     0       0.05 0.04 40"
  "torus        torus         100000  0.06 0.04 0"
  "block        block         100000  0.06 0.04 0"
  "scan         scan          100000  0.15 0.05 0"
)
status=0
printf "%-13s %6s %6s %7s %9s %10s %9s %10s %9s %8s %8s  %s\n" case tol min layers vertices scan2part over_tol part2scan over_pct time_s limit result
for row in "${CASES[@]}"; do
  read -r name synth points tol minl maxl <<<"$row"
  cloud="$OUT/$name.ply"
  [ -s "$cloud" ] || "$CLOUDRP" synth "$synth" -o "$cloud" $([ "$points" != 0 ] && echo --points "$points") >/dev/null
  rc=0
  "$CLOUDRP" slice "$cloud" -o "$OUT/$name-$METHOD.cli" --tol "$tol" --min-layer "$minl" \
    --method "$METHOD" --report "$OUT/$name-$METHOD.json" >/dev/null 2>"$OUT/$name-$METHOD.err" || rc=$?
  read -r layers vertices err over perr pover pok t < <(/usr/bin/python3 - "$OUT/$name-$METHOD.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["totals"]
print(t["layers"], t["vertices"], f'{t["max_err_3d"]:.4f}', t["points_over_tol"], f'{t["part_err_max"]:.4f}',
      f'{100 * t["part_over_fraction"]:.2f}', int(t["part_to_scan_within_tol"]), f'{r["times_s"]["total"]:.2f}')
PY
)
  ok=PASS
  [ "$over" = 0 ] || ok=FAIL
  [ "$pok" = 1 ] || ok=FAIL
  [ "$maxl" = 0 ] || [ "$layers" -le "$maxl" ] || ok=FAIL
  [ $rc -eq 0 ] || ok=FAIL
  [ "$ok" = PASS ] || status=1
  printf "%-13s %6s %6s %7s %9s %10s %9s %10s %9s %8s %8s  %s\n" "$name" "$tol" "$minl" "$layers" "$vertices" "$err" "$over" "$perr" "$pover" "$t" "$([ "$maxl" = 0 ] && echo - || echo "<=$maxl")" "$ok"
  # The report's per-layer errors must equal what `check` measures on the written file.
  "$CLOUDRP" check "$OUT/$name-$METHOD.cli" "$cloud" --tol "$tol" --json >"$OUT/$name-$METHOD.check.json" || true
  /usr/bin/python3 - "$OUT/$name-$METHOD.json" "$OUT/$name-$METHOD.check.json" <<'PY' || status=1
import json, sys
a = json.load(open(sys.argv[1]))["layers"]; b = json.load(open(sys.argv[2]))["layers"]
same = len(a) == len(b) and all(x["err_3d"] == y["err_3d"] and x["err_2d"] == y["err_2d"] and x["points"] == y["points"] and x["part_err"] == y["part_err"] for x, y in zip(a, b))
if not same: print(f"  {sys.argv[1]}: report and check differ"); sys.exit(1)
PY
done

# Speed and memory at the toy-cow scale: 1.1 million points, eps 0.7 mm, min layer 0.1 mm.
cow="$OUT/cow.ply"
[ -s "$cow" ] || "$CLOUDRP" synth cow -o "$cow" >/dev/null
info_s=$( { /usr/bin/time -f "%e" "$CLOUDRP" info "$cow" >/dev/null; } 2>&1 | tail -n 1)
load_ms=$("$CLOUDRP" info "$cow" --json | /usr/bin/python3 -c 'import json,sys; print(round(json.load(sys.stdin)["load_ms"],1))')
# The wall time is the median of three runs (the same stack each time): on this shared
# 2-core machine one run of the same binary on the same file has taken from 12.9 to 16.5 s.
rc=0
walls=()
rss_kb=0
for run in 1 2 3; do
  /usr/bin/time -f "%e %M" -o "$OUT/cow-$METHOD.time" "$CLOUDRP" slice "$cow" -o "$OUT/cow-$METHOD.cli" \
    --tol 0.7 --min-layer 0.1 --method "$METHOD" --report "$OUT/cow-$METHOD.json" >/dev/null 2>"$OUT/cow-$METHOD.err" || rc=$?
  read -r w kb < <(tail -n 1 "$OUT/cow-$METHOD.time")  # (time adds a line on a non-zero exit)
  walls+=("$w")
  [ "$kb" -gt "$rss_kb" ] && rss_kb=$kb
done
wall=$(printf "%s\n" "${walls[@]}" | sort -n | sed -n 2p)
read -r layers over err perr pok < <(/usr/bin/python3 -c "import json; t=json.load(open('$OUT/cow-$METHOD.json'))['totals']; print(t['layers'], t['points_over_tol'], round(t['max_err_3d'],4), round(t['part_err_max'],4), int(t['part_to_scan_within_tol']))")
ratio=$(/usr/bin/python3 -c "print(round($wall/$info_s,1))")
rss_mb=$((rss_kb / 1024))
ok=PASS
/usr/bin/python3 -c "import sys; sys.exit(0 if $wall < 10 and $wall < 20*$info_s and $rss_mb < 2048 and $over == 0 and $pok == 1 and $rc == 0 else 1)" || { ok=FAIL; status=1; }
echo
echo "cow 1.1M points, eps 0.7, min 0.1 ($METHOD): $layers layers, scan -> part $err mm ($over points over), part -> scan $perr mm;"
echo "  slice ${wall} s wall, the median of ${walls[*]} (limit 10 s), info ${info_s} s (load ${load_ms} ms) -> ratio ${ratio} (limit 20); peak ${rss_mb} MB (limit 2048): $ok"
exit $status
