#!/usr/bin/env bash
# The toy-cow-scale case (1.1 million points, eps 0.7 mm, min layer 0.1 mm) over several
# random samplings of the same cow (`cloudrp synth cow --seed S`), not only the one
# slice_cases.sh measures (seed 1): the search's layers, both halves and its time vary
# from one sampling to the next, and a figure from one seed says little of the next.
#   bench/cow_seeds.sh [--method was|ansas] [--seeds "1 2 3"] [--out DIR]
# Prints a line per seed and the median time; exits non-zero if a seed misses a half.
# Times are wall seconds on this machine, beside `cloudrp info` on the same file.
set -euo pipefail
cd "$(dirname "$0")/.."
METHOD=was
SEEDS="1 2 3 4 5 6 7"
OUT=bench-out
while [ $# -gt 0 ]; do
  case "$1" in
    --method) METHOD=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    *) echo "usage: $0 [--method was|ansas] [--seeds \"1 2 3\"] [--out DIR]" >&2; exit 2 ;;
  esac
done
CLOUDRP=build/cloudrp
[ -x "$CLOUDRP" ] || { echo "build first: cmake --build build" >&2; exit 2; }
mkdir -p "$OUT"
export CLOUDRP_NO_PROGRESS=1
status=0
times=()
printf "%5s %7s %10s %9s %10s %6s %8s %8s  %s\n" seed layers scan2part over_tol part2scan unheld slice_s info_s result
for s in $SEEDS; do
  cloud="$OUT/cow-seed$s.ply"
  [ -s "$cloud" ] || "$CLOUDRP" synth cow --seed "$s" -o "$cloud" >/dev/null
  info_s=$( { /usr/bin/time -f "%e" "$CLOUDRP" info "$cloud" >/dev/null; } 2>&1 | tail -n 1)
  rc=0
  /usr/bin/time -f "%e" -o "$OUT/cow-seed$s-$METHOD.time" "$CLOUDRP" slice "$cloud" -o "$OUT/cow-seed$s-$METHOD.cli" \
    --tol 0.7 --min-layer 0.1 --method "$METHOD" --report "$OUT/cow-seed$s-$METHOD.json" >/dev/null \
    2>"$OUT/cow-seed$s-$METHOD.err" || rc=$?
  wall=$(tail -n 1 "$OUT/cow-seed$s-$METHOD.time")
  read -r layers err over perr unheld pok < <(/usr/bin/python3 - "$OUT/cow-seed$s-$METHOD.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["totals"]
print(t["layers"], f'{t["max_err_3d"]:.4f}', t["points_over_tol"], f'{t["part_err_max"]:.4f}',
      len(r["unheld_layers"]), int(t["part_to_scan_within_tol"]))
PY
)
  ok=PASS
  { [ "$over" = 0 ] && [ "$pok" = 1 ] && [ $rc -eq 0 ]; } || { ok=FAIL; status=1; }
  times+=("$wall")
  printf "%5s %7s %10s %9s %10s %6s %8s %8s  %s\n" "$s" "$layers" "$err" "$over" "$perr" "$unheld" "$wall" "$info_s" "$ok"
done
median=$(printf "%s\n" "${times[@]}" | sort -n | /usr/bin/python3 -c "import sys; v=[float(x) for x in sys.stdin]; print(v[len(v)//2])")
echo "median slice time over seeds ($METHOD): ${median} s"
exit $status
