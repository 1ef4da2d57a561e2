#!/usr/bin/env bash
# Regenerates tests/regression/designs.json: designs optimized with the FEM in the
# loop for targets between 0.18 and 0.27 at both pressures, on the fast mesh
# dx = H/6, with the FEM mu_M of their verifying run. Run it (and commit the
# result, saying why) only when a solver change is meant to move mu_M.
#   tests/regression/make_designs.sh [groove binary]
set -euo pipefail
cd "$(dirname "$0")/../.."
groove=${1:-./build/app/groove}
work=${WORK:-out/regression}  # FEM runs cached here: a second call reuses them
mkdir -p "$work"
dx=0.16666666666666666
for case in "0.27 0.003" "0.265 0.003" "0.27 0.006" "0.25 0.006" "0.23 0.006"; do
  set -- $case
  "$groove" optimize --verify --target-mu "$1" --pext "$2" --dx "$dx" --grading 1 --error-dx 0 \
    --cache-dir "$work/cache" --out "$work/design_$1_$2.json" || true  # kept only if converged
done
/usr/bin/python3 - "$work" "$dx" <<'PY'
import glob, json, sys
work, dx = sys.argv[1], float(sys.argv[2])
designs = []
for path in sorted(glob.glob(f"{work}/design_*.json")):
    j = json.load(open(path))
    d = j["design"]
    if not j.get("converged"):
        print("skipped (did not converge):", path, file=sys.stderr)
        continue
    designs.append({"target": j["target"], "pext": j["pext"], "nx": d["nx"], "phi": d["phi"],
                    "depth": d["depth"], "groove_width": d["groove_width"],
                    "mu_M_reduced": j["mu_M_reduced"], "mu_M_fem": j["mu_M_fem"],
                    "evaluations": j["evaluations"], "periodic": j["fem"]["periodic"],
                    # a non-periodic sequence's mean peak moves by up to 2.5% when only
                    # the roundoff changes (measured: 1 against 2 threads)
                    "tolerance": 0.005 if j["fem"]["periodic"] else 0.03})
out = {"about": "designs from groove optimize --verify (tests/regression/make_designs.sh); "
                "test_optimized_designs simulates them again",
       "dx": dx, "cycles": 8, "verify_tol": 0.005,
       "tolerance_why": "relative, per design: 0.5% (the periodic criterion's own spread) for "
                        "periodic runs; 3% for runs whose peaks alternate (not periodic), whose "
                        "mean of the last 4 peaks moved by 2.5% between 1 and 2 threads. The "
                        "same binary at one thread reproduces either to ~1e-12.",
       "designs": designs}
json.dump(out, open("tests/regression/designs.json", "w"), indent=2)
print(json.dumps(out, indent=2))
PY
