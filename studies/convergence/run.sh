#!/usr/bin/env bash
# Mesh convergence of mu_M on the z-graded family (face cells dx in x and y, cells
# growing only in z away from the face): the flat block at P_ext = 0.003 and 0.006 and
# the grooved block phi = d = 0.5 (n_x = 1 and 3) at 0.003, each run to periodic
# stick-slip or CYCLES bulk slips, at face cells H/N for N in LEVELS; the flat block
# at 0.003 also at tol / 4 on the levels TOL4 (the time error); and every case on the
# default mesh with --error-estimate, whose bar analyse.py checks against the
# extrapolated value. analyse.py then writes summary.json, the table and the plot.
#   studies/convergence/run.sh
#   LEVELS   face resolutions N of dx = H/N (default "12 16 24 32 48")
#   FLAT48   the levels above 32 are run for the flat block at 0.003 only (default 1)
#   TOL4     the levels run again at tol / 4 (default: the finest of LEVELS)
#   OUT, CYCLES, THREADS, JOBS, GROOVE as in studies/paper/common.sh
# Every level is one sweep: finished runs are reused from the run cache, and a run
# killed part way continues from its checkpoint.
source "$(dirname "$0")/../paper/common.sh"
HERE="$ROOT/studies/convergence"
LEVELS="${LEVELS:-12 16 24 32 48}"
FLAT48="${FLAT48:-1}"
if [ "$QUICK" = 1 ]; then LEVELS="4 6 8"; fi
finest="${LEVELS##* }"
TOL4="${TOL4:-$finest}"

# The flat block from H/24 on: the hodlr face method and a fixed memory limit, so
# that its cache (every rung it visits: 9.9 GB at H/24) does not depend on what the
# machine has free when it starts (a cut cache reaches rungs from their neighbours,
# which moves the result by the time error).
flat_fine() {  # N
  if [ "$1" -ge 48 ]; then printf 'face-solver = "hodlr"\nmemory-limit = 20000\n'
  elif [ "$1" -ge 24 ]; then printf 'face-solver = "hodlr"\nmemory-limit = 11000\n'; fi
}

case_tables() {  # N [first]: the [[case]] tables of level N (first: only the first)
  local n="$1"
  printf '[[case]]\nlabel = "flat"\nphi = 0.0\npext = 0.003\n'; flat_fine "$n"
  [ "${2:-}" = first ] && return 0
  if [ "$n" -le 32 ] || [ "$FLAT48" != 1 ]; then
    printf '[[case]]\nlabel = "flat"\nphi = 0.0\npext = 0.006\n'; flat_fine "$n"
    printf '[[case]]\nlabel = "grooved"\nphi = 0.5\ndepth = 0.5\nnx = 1\npext = 0.003\n'
    # (n_x = 3 pillars are H/6 wide: two cells at least need dx <= H/12)
    if [ "$n" -ge 12 ]; then printf '[[case]]\nlabel = "grooved"\nphi = 0.5\ndepth = 0.5\nnx = 3\npext = 0.003\n'; fi
  fi
}

base() {  # the sweep's header and the [base] lines every run shares
  printf '[sweep]\nmode = "list"\n[base]\ncycles = %s\nu-max = 0.12\n' "$CYCLES"
}

level() {  # N [TOML lines [first]]: the sweep of face cells H/N
  local n="$1" extra="${2:-}" which="${3:-}"
  local dx
  dx=$("$PY" -c "print(repr(1.0 / $n))")
  base
  printf 'dx = %s\nuniform-y = true\ngrading = %s\ndx-max = %s\n' "$dx" "$GRADING" "$DX_MAX"
  if [ -n "$extra" ]; then printf "%b\n" "$extra"; fi
  case_tables "$n" "$which"
}

default_mesh() {  # every case on the default mesh, with the error bar it prints
  base
  printf 'error-estimate = true\n'
  case_tables 12  # (the default mesh's face cells: every case, no fine-mesh settings)
}

for n in $LEVELS; do level "$n" | sweep "convergence_h$n"; done
default_mesh | sweep convergence_default
for n in $TOL4; do level "$n" 'tol = 0.00025' first | sweep "convergence_h${n}_tol4"; done
"$PY" "$HERE/analyse.py" --out "$OUT" --into "$HERE" $LEVELS
