#!/usr/bin/env bash
# Where the FEM departs from the paper: the modelling and measuring choices that
# might move mu_M, S_c, the mu_M-S_c slope, the minimum after a slip and the stress
# left in the static region, each one flag away from the default run.
#   studies/paper-gap/variants.sh     (DX, OUT, CYCLES, THREADS, JOBS as in studies/paper/common.sh)
# Pass 1: every variant on the flat block and phi = d = 0.5 (n_x = 1) at P_ext =
# 0.003 and 0.006, L = 4; the SUBSET again at FINE_DX and at L = 2. Pass 2: phi = d = 0.5 at 0.003 again with a field
# snapshot at U_3 of its last cycle (picked from pass 1; the runs are
# deterministic), for sigma_f / p. Then analyse.py writes the table.
source "$(dirname "$0")/../paper/common.sh"
GAP="$ROOT/studies/paper-gap"
V=2.83e-05
# name|TOML lines of the variant (\n between lines)
VARIANTS=(
  'default|'
  'relax-plate-free|relax-plate = "free"'
  'relax-no-shear|relax-friction = "none"'
  'relax-free-no-shear|relax-plate = "free"\nrelax-friction = "none"'
  'relax-dynamic|relax-time = 1e5'
  'V/4|V = 7.075e-06'
  'V/2|V = 1.415e-05'
  '2V|V = 5.66e-05'
  've/10|ve = 7.075e-08'
  'slip-above-V|slip-threshold = 2.83e-05'
  'tol/10|tol = 1e-4'
  'bilateral|normal-contact = "bilateral"'
  'V/4,ve/4|V = 7.075e-06\nve = 1.76875e-07'
  '2V,2ve|V = 5.66e-05\nve = 1.415e-06'
)
# the variants that move the result, again on the finer mesh and on the shorter block
SUBSET=(default relax-free-no-shear bilateral 'V/4,ve/4')
if [ "$QUICK" = 1 ]; then VARIANTS=("${VARIANTS[0]}" "${VARIANTS[1]}" "${VARIANTS[11]}"); SUBSET=(default); fi
base() {  # [DX] [L]
  cat <<TOML
[sweep]
mode = "list"
[base]
nx = 1
cycles = $CYCLES
u-max = 0.08
L = ${2:-4.0}
TOML
  mesh_toml "${1:-$DX}"
}
subset() {  # the SUBSET's cases
  for v in "${VARIANTS[@]}"; do
    for name in "${SUBSET[@]}"; do [ "${v%%|*}" = "$name" ] && designs "${v%%|*}" "${v#*|}"; done
  done
  return 0
}
designs() {  # the [[case]] tables of one variant
  local label="$1" extra="$2"
  for pext in 0.003 0.006; do
    printf '[[case]]\nlabel = "%s"\nphi = 0.0\npext = %s\n' "$label" "$pext"
    if [ -n "$extra" ]; then printf "%b\n" "$extra"; fi
    printf '[[case]]\nlabel = "%s"\nphi = 0.5\ndepth = 0.5\npext = %s\n' "$label" "$pext"
    if [ -n "$extra" ]; then printf "%b\n" "$extra"; fi
  done
}
{ base; for v in "${VARIANTS[@]}"; do designs "${v%%|*}" "${v#*|}"; done; } | sweep paper_gap
{ base "$FINE_DX"; subset; } | sweep paper_gap_fine
{ base "$DX" 2.0; subset; } | sweep paper_gap_L2
# Pass 2: the grooved design at 0.003 with a snapshot at U_3 of each variant's last cycle.
{
  base
  for v in "${VARIANTS[@]}"; do
    label="${v%%|*}" extra="${v#*|}"
    run=$("$PY" "$GAP/analyse.py" run-of "$OUT/paper_gap" "$label" 0.5 0.003)
    U3=$("$PY" "$GAP/analyse.py" u3 "$run")
    printf '[[case]]\nlabel = "%s"\nphi = 0.5\ndepth = 0.5\npext = 0.003\nsnapshot-u = "%s"\n' "$label" "$U3"
    if [ -n "$extra" ]; then printf "%b\n" "$extra"; fi
  done
  # and the default on the finer mesh: how the region without pressure changes with the mesh
  run=$("$PY" "$GAP/analyse.py" run-of "$OUT/paper_gap_fine" default 0.5 0.003)
  printf '[[case]]\nlabel = "default, FINE_DX"\nphi = 0.5\ndepth = 0.5\npext = 0.003\nsnapshot-u = "%s"\ndx = %s\n' \
    "$("$PY" "$GAP/analyse.py" u3 "$run")" "$FINE_DX"
} | sweep paper_gap_u3
# alpha of the reduced model calibrated on each variant's four runs (L = 4, default mesh)
mkdir -p "$OUT/paper_gap_alpha"
for v in "${VARIANTS[@]}"; do
  label="${v%%|*}"
  mapfile -t files < <("$PY" "$GAP/analyse.py" runs-of "$OUT/paper_gap" "$label")
  # (calibrate refuses runs that are not periodic: such a variant gets no alpha)
  "$GROOVE" -q calibrate "${files[@]}" --out "$OUT/paper_gap_alpha/${label//\//_}.json" ||
    echo "paper-gap: no alpha for $label" >&2
done
"$PY" "$GAP/analyse.py" table "$OUT/paper_gap.json" "$OUT/paper_gap_u3" "$OUT/paper_gap" "$OUT/paper_gap_fine" "$OUT/paper_gap_L2" \
  --alpha "$OUT/paper_gap_alpha"
