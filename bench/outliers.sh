#!/usr/bin/env bash
# Issue 14's figures (stray points), measured in one run:
#   1. every `cloudrp synth` case at its default size keeps every point (`info` counts
#      what --outliers auto would leave out: 0 expected);
#   2. the thesis sphere (full density, eps 0.08) with 14 isolated strays 0.4-1.4 mm off
#      and a cluster of 30: layers and loops clean, with the strays (auto), with the
#      strays kept (--outliers off); every stray reported;
#   3. speed: the 1.1-million-point cow with strays, sliced at eps 0.7 / min 0.1 as in
#      slice_cases.sh; the detection's time (and the k-d tree's, which the slicer
#      needed anyway) as a ratio to the slice time of the same run (limit 10 %).
#   bench/outliers.sh [--out DIR] [--no-cow]
# Prints one table per part; exits non-zero if any figure misses its limit.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=bench-out
COW=1
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=$2; shift 2 ;;
    --no-cow) COW=0; shift ;;
    *) echo "usage: $0 [--out DIR] [--no-cow]" >&2; exit 2 ;;
  esac
done
CLOUDRP=${CLOUDRP:-build/cloudrp}
[ -x "$CLOUDRP" ] || { echo "build first: cmake --build build" >&2; exit 2; }
mkdir -p "$OUT"
export CLOUDRP_NO_PROGRESS=1
status=0

# The strays of tests/support/stray_points.h, as text: for a sphere of radius R about C,
# or (cow) far off a bounding box.
strays() {
  /usr/bin/python3 - "$@" <<'PY'
import math, sys
R, cx, cy, cz, scale = (float(v) for v in sys.argv[1:6])
def spiral(i, n):
    g = 2.399963229728653; z = 1 - (2 * i + 1) / n; r = math.sqrt(max(0, 1 - z * z))
    return (r * math.cos(g * i), r * math.sin(g * i), z)
for i in range(14):
    off = scale * (0.4 + i / 13); d = spiral(i, 14)
    rr = R - off if i % 4 == 1 else R + off
    print("%.9g %.9g %.9g" % (cx + rr * d[0], cy + rr * d[1], cz + rr * d[2]))
n = math.sqrt(2.25); c = [(R + scale) * v / n for v in (1, 1, 0.5)]
for i in range(30):
    r = scale * 0.08 * ((i + 0.5) / 30) ** (1 / 3); d = spiral(i, 30)
    print("%.9g %.9g %.9g" % (cx + c[0] + r * d[0], cy + c[1] + r * d[1], cz + c[2] + r * d[2]))
PY
}

echo "1. clean clouds (default sizes): points auto leaves out"
printf "%-13s %9s %9s %8s  %s\n" case points spacing outliers result
for name in sphere four-spheres trihedron torus block scan cow; do
  cloud="$OUT/clean-$name.ply"
  [ -s "$cloud" ] || "$CLOUDRP" synth "$name" -o "$cloud" >/dev/null
  read -r points spacing count < <("$CLOUDRP" info "$cloud" --json | /usr/bin/python3 -c \
    'import json,sys; j=json.load(sys.stdin); print(j["points"], round(j["spacing_mm"],5), j["outliers"]["count"])')
  ok=PASS; [ "$count" = 0 ] || { ok=FAIL; status=1; }
  printf "%-13s %9s %9s %8s  %s\n" "$name" "$points" "$spacing" "$count" "$ok"
done

echo
echo "2. the thesis sphere, eps 0.08 mm, min layer 0.04 mm"
"$CLOUDRP" synth sphere -o "$OUT/sphere.xyz" >/dev/null
{ cat "$OUT/sphere.xyz"; strays 2 0 0 0 1; } >"$OUT/sphere-strays.xyz"
printf "%-22s %7s %6s %9s %9s %10s  %s\n" cloud layers loops vertices outliers scan2part exit
declare -A LAYERS LOOPS
for run in "clean sphere.xyz auto" "strays sphere-strays.xyz auto" "strays-kept sphere-strays.xyz off"; do
  read -r tag file mode <<<"$run"
  rc=0
  "$CLOUDRP" slice "$OUT/$file" -o "$OUT/sphere-$tag.cli" --tol 0.08 --min-layer 0.04 --outliers "$mode" \
    --report "$OUT/sphere-$tag.json" >"$OUT/sphere-$tag.out" 2>"$OUT/sphere-$tag.err" || rc=$?
  read -r layers loops vertices count err < <(/usr/bin/python3 -c "import json; j=json.load(open('$OUT/sphere-$tag.json')); t=j['totals']; print(t['layers'], t['loops'], t['vertices'], j['outliers']['count'], round(t['max_err_3d'],4))")
  LAYERS[$tag]=$layers; LOOPS[$tag]=$loops
  printf "%-22s %7s %6s %9s %9s %10s  %s\n" "$tag ($mode)" "$layers" "$loops" "$vertices" "$count" "$err" "$rc"
done
[ "${LAYERS[clean]}" = "${LAYERS[strays]}" ] && [ "${LOOPS[clean]}" = "${LOOPS[strays]}" ] || { echo "  FAIL: strays change the part"; status=1; }
grep -q "^44 points left out as outliers" "$OUT/sphere-strays.out" || { echo "  FAIL: slice did not say 44 points were left out"; status=1; }
/usr/bin/python3 - "$OUT/sphere-strays.json" "$OUT/sphere.xyz" <<'PY' || status=1
import json, sys
o = json.load(open(sys.argv[1]))["outliers"]
clean = sum(1 for _ in open(sys.argv[2]))
want = list(range(clean, clean + 44))
got = [p["index"] for p in o["points"]]
rules = [p["rule"] for p in o["points"]]
ok = got == want and rules == ["isolated"] * 14 + ["small_cluster"] * 30
print("  every stray reported by its rule:", "PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY

if [ "$COW" = 1 ]; then
  echo
  echo "3. speed: the cow (1.1 M points) with 44 strays 96-124 mm from its middle (6 mm and more off), eps 0.7, min 0.1"
  [ -s "$OUT/cow.xyz" ] || "$CLOUDRP" synth cow -o "$OUT/cow.xyz" >/dev/null
  { cat "$OUT/cow.xyz"; strays 110 10 0 60 10; } >"$OUT/cow-strays.xyz"
  rc=0
  "$CLOUDRP" slice "$OUT/cow-strays.xyz" -o "$OUT/cow-strays.cli" --tol 0.7 --min-layer 0.1 \
    --report "$OUT/cow-strays.json" >"$OUT/cow-strays.out" 2>"$OUT/cow-strays.err" || rc=$?
  /usr/bin/python3 - "$OUT/cow-strays.json" "$rc" <<'PY' || status=1
import json, sys
j = json.load(open(sys.argv[1])); t = j["times_s"]; o = j["outliers"]
slice_s = t["total"] - t["load"]
det, tree = t["outliers"], t["tree_and_spacing"]
print(f"  points {j['cloud']['points']}, left out {o['count']} ({o['isolated']} isolated, {o['small_cluster']} in {o['clusters']} small cluster(s)); slice exit {sys.argv[2]}")
print(f"  slice {slice_s:.2f} s (load {t['load']:.2f} s apart); k-d tree and spacing {tree:.3f} s; detection {det:.3f} s")
print(f"  detection / slice = {100 * det / slice_s:.2f} %; (tree + detection) / slice = {100 * (det + tree) / slice_s:.2f} %  (limit 10 %)")
ok = o["count"] == 44 and (det + tree) < 0.1 * slice_s
print("  ", "PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
fi
exit $status
