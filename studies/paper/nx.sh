#!/usr/bin/env bash
# Fig. 14: S_c and mu_M against the number of pillars n_x for phi = 0.5, d = 0.5
# at P_ext = 0.003 and 0.006. Every n_x runs on the same mesh, fine enough for
# two cells across the narrowest pillar, (1 - phi) / (2 n_x): H/8 for n_x <= 2,
# the default; NX_MAX=3 runs n_x = 1..3 at H/12, and n_x = 4..6 need H/16..H/24
# (the paper's range; hours per run on 2 cores).
#   studies/paper/nx.sh
source "$(dirname "$0")/common.sh"
NX_MAX="${NX_MAX:-2}"
NX_DX="${NX_DX:-$(awk -v n="$NX_MAX" 'BEGIN{print 0.5 / (2 * n)}')}"
PEXTS=0.003,0.006
if [ "$QUICK" = 1 ]; then NX_MAX=2; NX_DX=0.125; PEXTS=0.003; CYCLES=2; fi
{ printf '[sweep]\nmode = "list"\n[base]\nphi = 0.5\ndepth = 0.5\ndx = %s\ncycles = %s\nu-max = 0.08\n' "$NX_DX" "$CYCLES"
  "$PY" "$HERE/paperlib.py" cases pext="$PEXTS" nx="$(seq -s, 1 "$NX_MAX")"; } | sweep nx
if [ "${PLOT:-1}" = 1 ]; then "$PY" "$HERE/plot_nx.py" "$OUT"; fi
