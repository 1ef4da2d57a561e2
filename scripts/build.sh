#!/usr/bin/env bash
# Configures and builds groove (Release) in build/. Idempotent.
#   scripts/build.sh            everything: libraries, the CLI, tests, benchmarks, examples
#   scripts/build.sh TARGET...  only these targets and what they need (e.g. groove)
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f build/CMakeCache.txt ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${generator[@]}"
targets=()
[ $# -eq 0 ] || targets=(--target "$@")
cmake --build build -j"$(nproc)" "${targets[@]}"
