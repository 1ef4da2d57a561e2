#!/usr/bin/env bash
# Fig. 14: S_c and mu_M against the number of pillars n_x for phi = 0.5, d = 0.5
# at P_ext = 0.003 and 0.006. Every n_x runs on the same mesh (DX and GRADING of
# common.sh), refined where the narrowest pillar, (1 - phi) / n_x, would get less
# than two cells: n_x <= 3 at the default graded H/12, n_x = 4..6 need H/16..H/24.
# NX_LIST (default 1..NX_MAX, NX_MAX default 2) and PEXTS (default 0.003,0.006)
# pick a subset, NX_DX forces the mesh, NX_GRADING its grading, e.g. n_x = 1..6 at
# graded H/24 and one pressure:
#   NX_LIST=1,2,3,4,5,6 NX_DX=0.0416666666666667 PEXTS=0.003 studies/paper/nx.sh
#   studies/paper/nx.sh
source "$(dirname "$0")/common.sh"
NX_MAX="${NX_MAX:-2}"
NX_LIST="${NX_LIST:-$(seq -s, 1 "$NX_MAX")}"
NX_MAX="$(tr , '\n' <<< "$NX_LIST" | sort -n | tail -n 1)"
NX_DX="${NX_DX:-$(awk -v n="$NX_MAX" -v dx="$DX" 'BEGIN{p = 0.5 / (2 * n); print p < dx ? p : dx}')}"
GRADING="${NX_GRADING:-$GRADING}"
PEXTS="${PEXTS:-0.003,0.006}"
if [ "$QUICK" = 1 ]; then NX_LIST=1,2; NX_DX=0.125; PEXTS=0.003; CYCLES=2; fi
{ printf '[sweep]\nmode = "list"\n[base]\nphi = 0.5\ndepth = 0.5\ncycles = %s\nu-max = 0.08\n' "$CYCLES"
  mesh_toml "$NX_DX"
  "$PY" "$HERE/paperlib.py" cases pext="$PEXTS" nx="$NX_LIST"; } | sweep nx
if [ "${PLOT:-1}" = 1 ]; then "$PY" "$HERE/plot_nx.py" "$OUT"; fi
