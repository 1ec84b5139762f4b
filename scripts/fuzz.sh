#!/usr/bin/env bash
# Build the libFuzzer targets (fuzz/fuzz_*.cpp) with clang in build-fuzz/ and run each,
# one after the other, for FUZZ_SECONDS on a copy of its seed corpus (fuzz/corpus/NAME/),
# then print, per target: executions, exec/s, crashes (0 expected), the corpus size at
# the end, and libFuzzer's coverage figures (cov: edges, ft: features) at the end.
# Crash inputs land in build-fuzz/artifacts/NAME/; exit status 1 if any target crashed.
#
#   scripts/fuzz.sh                          # every target, 60 s each
#   FUZZ_SECONDS=600 scripts/fuzz.sh ply     # one target (fuzz_ply), 10 minutes
#   scripts/fuzz.sh 600 modbus_pdu sim_commands   # a first numeric argument: seconds
#
# Environment: FUZZ_SECONDS (60), FUZZ_MAX_LEN (16384 bytes), FUZZ_RSS_MB (2048: an
# allocation beyond it counts as a crash), NICE (10), JOBS (2), FUZZ_NO_BUILD (set: skip the
# configure and build, e.g. when two runs share build-fuzz/ in parallel).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then FUZZ_SECONDS=$1; shift; fi
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
FUZZ_MAX_LEN=${FUZZ_MAX_LEN:-16384}
FUZZ_RSS_MB=${FUZZ_RSS_MB:-2048}
NICE=${NICE:-10}
JOBS=${JOBS:-2}
BUILD=build-fuzz

if [ $# -gt 0 ]; then
  names=("$@")
else
  names=()
  for f in fuzz/fuzz_*.cpp; do n=$(basename "$f" .cpp); names+=("${n#fuzz_}"); done
fi
targets=()
for n in "${names[@]}"; do targets+=("fuzz_$n"); done

if [ -z "${FUZZ_NO_BUILD:-}" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCLOUDRP_FUZZ=ON -DCLOUDRP_TESTS=OFF -DCLOUDRP_BENCH=OFF >/dev/null
  nice -n "$NICE" cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}" >/dev/null
fi

status=0
printf '%-18s %12s %8s %8s %8s %8s %8s\n' target runs exec/s crashes corpus cov ft
for n in "${names[@]}"; do
  exe="$BUILD/fuzz/fuzz_$n"
  corpus="$BUILD/corpus/$n"
  art="$BUILD/artifacts/$n"
  log="$BUILD/fuzz_$n.log"
  mkdir -p "$corpus" "$art"
  [ -d "fuzz/corpus/$n" ] && cp -n fuzz/corpus/"$n"/* "$corpus"/ 2>/dev/null || true
  # -fork=0: one process; stop at the first crash so it is reported, not lost.
  nice -n "$NICE" "$exe" "$corpus" -max_total_time="$FUZZ_SECONDS" -max_len="$FUZZ_MAX_LEN" \
    -rss_limit_mb="$FUZZ_RSS_MB" -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$art/" >"$log" 2>&1 || true
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  crashes=$(find "$art" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
    -o -name 'oom-*' -o -name 'slow-unit-*' \) | wc -l)
  size=$(find "$corpus" -type f | wc -l)
  # The last status line libFuzzer printed ("#N DONE cov: C ft: F corp: ...").
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  printf '%-18s %12s %8s %8s %8s %8s %8s\n' "fuzz_$n" "${runs:-?}" "${rate:-?}" "$crashes" "$size" \
    "${cov:-?}" "${ft:-?}"
  if [ "$crashes" -ne 0 ]; then
    status=1
    echo "  crash inputs in $art/ (log: $log)"
  fi
done
exit $status
