#!/usr/bin/env bash
# Fig. 14: S_c and mu_M against the number of pillars n_x for phi = 0.5, d = 0.5
# at P_ext = 0.003 and 0.006. Every n_x runs on the same mesh, fine enough for
# two cells across the narrowest pillar, (1 - phi) / (2 n_x): H/8 for n_x <= 2,
# the default; NX_MAX=3 runs n_x = 1..3 at H/12, and n_x = 4..6 need H/16..H/24
# (the paper's range; hours per run on uniform meshes, minutes on graded ones).
# NX_LIST (default 1..NX_MAX) and PEXTS (default 0.003,0.006) pick a subset, e.g.
# n_x = 1 and 4 at H/16 and one pressure:
#   NX_LIST=1,4 NX_DX=0.0625 PEXTS=0.003 OUT=out/studies_h16 studies/paper/nx.sh
# NX_GRADING=1.2 grades the mesh away from the face (cells up to H/4): the pillars
# keep their two cells at a fraction of the cost.
#   studies/paper/nx.sh
source "$(dirname "$0")/common.sh"
NX_MAX="${NX_MAX:-2}"
NX_LIST="${NX_LIST:-$(seq -s, 1 "$NX_MAX")}"
NX_MAX="$(tr , '\n' <<< "$NX_LIST" | sort -n | tail -n 1)"
NX_DX="${NX_DX:-$(awk -v n="$NX_MAX" 'BEGIN{print 0.5 / (2 * n)}')}"
PEXTS="${PEXTS:-0.003,0.006}"
if [ "$QUICK" = 1 ]; then NX_LIST=1,2; NX_DX=0.125; PEXTS=0.003; CYCLES=2; fi
{ printf '[sweep]\nmode = "list"\n[base]\nphi = 0.5\ndepth = 0.5\ndx = %s\ncycles = %s\nu-max = 0.08\n' "$NX_DX" "$CYCLES"
  if [ -n "${NX_GRADING:-}" ]; then printf 'grading = %s\ndx-max = 0.25\n' "$NX_GRADING"; fi
  "$PY" "$HERE/paperlib.py" cases pext="$PEXTS" nx="$NX_LIST"; } | sweep nx
if [ "${PLOT:-1}" = 1 ]; then "$PY" "$HERE/plot_nx.py" "$OUT"; fi
