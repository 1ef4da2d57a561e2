#!/usr/bin/env bash
# The main job on built-in defaults. Until the design optimizer lands this is the
# reduced model of the default design (P_ext = 0.003, phi = 0.5, d = 0.5, n_x = 3):
# its closed forms, and its 1D stick-slip dynamics to periodic stick-slip, with
# the run file in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/app/groove theory --simulate --until-periodic --cycles 20 --out out/reduced.h5 "$@"
