#!/usr/bin/env bash
# The face methods side by side (dense: S read off the factor and a dense LU;
# hodlr: S and the LU in hierarchical low-rank form), on the flat block's z-graded
# meshes (--uniform-y, grading 1.2 up to H/4), half model, one thread:
#   kernels  bench/face_method_benchmark: making the face system, a refresh, a solve,
#            a product and the memory, on the same factorization, at H/16 ... H/48
#            (KERNEL_MESHES, default "16 24 32"; H/48 needs ~13 GB and ~7 min)
#   runs     groove simulate over the same steps (RUN_STEPS, default 1500) with both
#            methods at H/12 and H/16 (RUN_MESHES), the cache cut by --memory-limit
#            (RUN_MEMORY_MB, default 5000) as fine meshes need
# Writes OUT/kernels.txt, OUT/<mesh>_<method>.json and OUT/summary.json.
#   studies/fem/face_methods.sh [OUT]     (default studies/fem/measured/face-methods-VERSION)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
GROOVE="${GROOVE:-$ROOT/build/app/groove}"
BENCH="${BENCH:-$ROOT/build/bench/face_method_benchmark}"
KERNEL_MESHES="${KERNEL_MESHES:-16 24 32}"
RUN_MESHES="${RUN_MESHES:-12 16}"
RUN_STEPS="${RUN_STEPS:-1500}"
RUN_MEMORY_MB="${RUN_MEMORY_MB:-5000}"
version="$("$GROOVE" --version | awk '{print $2}')"
OUT="${1:-$ROOT/studies/fem/measured/face-methods-$version}"
mkdir -p "$OUT"
export OMP_NUM_THREADS=1

# shellcheck disable=SC2086
"$BENCH" $KERNEL_MESHES | tee "$OUT/kernels.txt"

for div in $RUN_MESHES; do
  dx=$(python3 -c "print(1/$div)")
  for method in dense hodlr; do
    echo "H/$div $method ..." >&2
    "$GROOVE" simulate --phi 0 --dx "$dx" --uniform-y --grading 1.2 --dx-max 0.25 --cycles 2 \
      --max-steps "$RUN_STEPS" --memory-limit "$RUN_MEMORY_MB" --face-solver "$method" \
      --out "$OUT/H${div}_$method.h5" --json > "$OUT/H${div}_$method.json"
  done
done

${PYTHON:-python3} - "$OUT" <<'PY'
import json, pathlib, sys
import h5py
out = pathlib.Path(sys.argv[1])
runs = []
for f in sorted(out.glob("H*_*.json")):
    j = json.loads(f.read_text())
    i = j["implicit"]
    with h5py.File(f.with_suffix(".h5")) as h:
        U_end = float(h["timeseries/U"][-1])
    runs.append({"mesh": f.stem.split("_")[0], "method": i["face_solver"], "steps": i["accepted"],
                 "U_end": U_end,
                 "wall_s": j["wall_s"], "factorizations": i["factorizations"], "lu": i["lu"],
                 "newton_iterations": i["newton_iterations"], "seconds": i["seconds"],
                 "cache": j["memory"]["cache"], "peak_rss_mb": j["memory"]["peak_rss_mb"],
                 "estimate_mb": j["memory"]["estimate_mb"]})
(out / "summary.json").write_text(json.dumps({"runs": runs}, indent=1) + "\n")
for r in runs:
    print(f"{r['mesh']:>4} {r['method']:>6}: {r['steps']} steps to U {r['U_end']:.5f}, {r['wall_s']:7.1f} s, "
          f"{r['factorizations']} factorizations "
          f"(cache {r['cache']}), {r['lu']} refreshes, face Newton {r['seconds']['newton']:.1f} s, "
          f"peak {r['peak_rss_mb']:.0f} MB")
PY
rm -f "$OUT"/H*_*.h5 "$OUT"/H*_*.xdmf
