#!/usr/bin/env bash
# Figs. 2, 4, 5, 8 and 15: the stick-slip traces and the contact-face maps of the
# flat block and of phi = 0.5, d = 0.5 at P_ext = 0.003.
#   studies/paper/traces.sh        (DX, OUT, ... as in common.sh)
# Pass 1 runs both designs; pass 2 re-runs phi = 0.5 with field snapshots at
# U_1..U_4 and along the last precursor (picked from pass 1: the runs are
# deterministic, so pass 2 retraces pass 1 exactly); pass 3 runs both designs
# again at FINE_DX (the convergence check). Then the pictures.
source "$(dirname "$0")/common.sh"
base() {  # DX
  cat <<TOML
[sweep]
mode = "list"
[base]
pext = 0.003
depth = 0.5
nx = 1
cycles = $CYCLES
u-max = 0.08
TOML
  mesh_toml "${1:-$DX}"
}
{ base; printf '[[case]]\nphi = 0.0\n[[case]]\nphi = 0.5\n'; } | sweep traces
phi05=$("$PY" "$HERE/paperlib.py" run-of "$OUT/traces" phi=0.5)
snaps=$("$PY" "$HERE/paperlib.py" pick-snapshots "$phi05")
{ base; printf '[[case]]\nphi = 0.5\nsnapshot-u = "%s"\n' "$snaps"; } | sweep traces_snapshots
{ base "$FINE_DX"; printf '[[case]]\nphi = 0.0\n[[case]]\nphi = 0.5\n'; } | sweep traces_fine
if [ "${PLOT:-1}" = 1 ]; then "$PY" "$HERE/plot_traces.py" "$OUT"; fi
