#!/usr/bin/env bash
# The operator console on the embedded simulated machines, for a newcomer: install,
# build, start `cloudrp serve` on loopback with the profiles in config/profiles (each
# an embedded simulated machine) and print the address to open in a browser.
# State (database, uploads, journals, the machines' own state) in serve-state/; it
# survives a restart. Stop with Ctrl-C.
#   scripts/serve.sh [--bind 127.0.0.1:8765] [any other `cloudrp serve` option]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh

echo "== build (build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target cloudrp >/dev/null

echo "== the console (docs/console.md); the thesis sphere to upload: serve-state/sphere.ply"
mkdir -p serve-state
[ -f serve-state/sphere.ply ] || build/cloudrp synth sphere -o serve-state/sphere.ply >/dev/null
# cloudrp serve prints "cloudrp serve: listening on http://HOST:PORT/ ..." once it accepts.
exec build/cloudrp serve --machines config/profiles --state-dir serve-state/state "$@"
