#!/usr/bin/env bash
# Explicit reference against implicit TR-BDF2 on the same mesh, one after the
# other on the same machine: wall time, steps, mu_M, S_c, and their ratios.
# One thread each (OMP_NUM_THREADS=1) unless the caller sets it.
#   studies/fem/compare_integrators.sh [dx] [extra simulate flags...]
set -euo pipefail
cd "$(dirname "$0")/../.."
dx=${1:-0.25}; shift || true
out=${OUT:-out/compare/$dx}; mkdir -p "$out"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
for integ in explicit implicit; do
  "${GROOVE:-./build/app/groove}" simulate --integrator "$integ" --phi 0 --dx "$dx" --u-max 0.06 --cycles 6 \
    --out "$out/$integ.h5" --json "$@" > "$out/$integ.json"
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
e, i = (json.load(open(f"{d}/{k}.json")) for k in ("explicit", "implicit"))
print("| integrator | wall s | steps | mu_M | S_c | cycles | energy residual |")
print("|---|---|---|---|---|---|---|")
for name, j in (("explicit", e), ("implicit", i)):
    print(f"| {name} | {j['wall_s']:.1f} | {j['steps']} | {j['mu_M']:.6f} | {j['S_c']:.4f} | "
          f"{j['cycles']} | {j['energy']['relative_residual']:.1e} |")
print(f"\nspeed-up {e['wall_s'] / i['wall_s']:.2f}x, steps ratio {e['steps'] / i['steps']:.0f}x, "
      f"mu_M difference {100 * (i['mu_M'] / e['mu_M'] - 1):+.4f}%")
PY
