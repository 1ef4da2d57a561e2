#!/usr/bin/env bash
# The main job on built-in defaults: grooves for mu_M = 0.27 at P_ext = 0.003 (the
# paper's material and block), proposed by the reduced model (alpha = 0.2) and
# verified and corrected with the 3D FEM on the default mesh (graded from dx = H/12),
# with an error bar from graded H/16. Writes out/design.json, out/design.msh and
# out/design_trace.png;
# FEM runs are cached in out/runs-cache (a second run reuses them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh groove   # only the binary it runs
mkdir -p out
./build/app/groove optimize --verify --out out/design.json --mesh-out out/design.msh \
  --plot out/design_trace.png --cache-dir out/runs-cache "$@"
