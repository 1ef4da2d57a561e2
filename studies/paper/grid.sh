#!/usr/bin/env bash
# Figs. 3, 6, 7, 10 and 11: mu_M and S_c against d = 0.05..0.5 for phi = 0, 0.25, 0.5, 0.75 at
# P_ext = 0.003 and 0.006 (L/H = 4), mu_M against S_c, and both against kappa with
# the closed form at the paper's alpha = 0.2 and at alpha calibrated on these runs.
# A subset is re-run at FINE_DX to show how far the mesh moves the numbers.
#   studies/paper/grid.sh
source "$(dirname "$0")/common.sh"
L="${L:-4}"
NAME="${NAME:-grid}"
if [ "$QUICK" = 1 ]; then PHIS=0,0.5; DEPTHS=0.5; PEXTS=0.003; else PHIS=0,0.25,0.5,0.75; DEPTHS="${DEPTHS:-0.05,0.1,0.25,0.5}"; PEXTS="${PEXTS:-0.003,0.006}"; fi
header() {
  printf '[sweep]\nmode = "list"\n[base]\nL = %s\nnx = 1\ncycles = %s\nu-max = %s\n' \
    "$L" "$CYCLES" "$(echo "$L" | awk '{print 0.02 * $1}')"
  mesh_toml "$1"
}
{ header "$DX"; "$PY" "$HERE/paperlib.py" cases pext="$PEXTS" phi="$PHIS" depth="$DEPTHS"; } | sweep "$NAME"
# The convergence subset: the flat block and phi = 0.5, d = 0.5 at the lowest pressure.
{ header "$FINE_DX"; "$PY" "$HERE/paperlib.py" cases pext="${PEXTS%%,*}" phi=0,0.5 depth=0.5; } | sweep "${NAME}_fine"
# alpha calibrated on these runs (both quantities), for the kappa figures.
"$GROOVE" calibrate "$OUT/$NAME"/runs/*.h5 --out "$OUT/${NAME}_alpha.json" > "$OUT/${NAME}_calibrate.txt" 2>&1 ||
  echo "calibrate: see $OUT/${NAME}_calibrate.txt" >&2
if [ "${PLOT:-1}" = 1 ]; then "$PY" "$HERE/plot_grid.py" "$OUT" "$NAME"; fi
