# Shared settings of the paper studies (sourced by every study script).
#   GROOVE    the groove executable          (default: build/app/groove of this checkout)
#   DX        the study mesh's face cells    (default 0.0833 = H/12: the default mesh)
#   FINE_DX   the convergence subset's       (default 0.0625 = H/16)
#   GRADING   cell growth away from the face (default 1.2; 1: uniform meshes)
#   DX_MAX    largest graded cell            (default 0.25 = H/4)
#   OUT       where runs, indices and PNGs go (default out/studies)
#   CYCLES    bulk slips per run at most     (default 8)
#   QUICK=1   a smoke run on tiny meshes (the ctest uses it): few cases, H/4
#   THREADS   threads for each sweep (default: every core); its cases run side by side
#   JOBS      cases at once (default 0: one per thread; the same digits as one at a time)
#   RANKS     MPI ranks per sweep instead (default 1: no MPI)
# Every run goes through `groove sweep`, so a study started again reuses every
# finished run (the cache key is every resolved input plus the code version).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
GROOVE="${GROOVE:-$ROOT/build/app/groove}"
DX="${DX:-0.0833333333333333}"
FINE_DX="${FINE_DX:-0.0625}"
GRADING="${GRADING:-1.2}"
DX_MAX="${DX_MAX:-0.25}"
OUT="${OUT:-out/studies}"
CYCLES="${CYCLES:-8}"
QUICK="${QUICK:-0}"
PY="${PYTHON:-/usr/bin/python3}"
HERE="$ROOT/studies/paper"
THREADS="${THREADS:-$(nproc)}"
JOBS="${JOBS:-0}"
if [ "$QUICK" = 1 ]; then DX=0.25; FINE_DX=0.1666666666666667; GRADING=1; CYCLES=3; fi
[ -x "$GROOVE" ] || { echo "studies: no groove executable at $GROOVE (build first, or set GROOVE)" >&2; exit 2; }
mkdir -p "$OUT"

# mesh_toml DX: the [base] lines of a mesh with face cells DX (graded unless GRADING = 1).
mesh_toml() {
  printf 'dx = %s\n' "$1"
  if [ "$GRADING" != 1 ]; then printf 'grading = %s\ndx-max = %s\n' "$GRADING" "$DX_MAX"; fi
}

# sweep NAME: the TOML on stdin becomes $OUT/NAME.toml and runs into $OUT/NAME.
sweep() {
  local name="$1"
  cat > "$OUT/$name.toml"
  echo "== $name: $(grep -c '^\[\[case\]\]' "$OUT/$name.toml" || true) cases" >&2
  local t0=$SECONDS
  if [ "${RANKS:-1}" -gt 1 ]; then
    local root=(); [ "$(id -u)" = 0 ] && root=(--allow-run-as-root)
    OMP_NUM_THREADS=1 mpirun "${root[@]}" --oversubscribe -x OMP_NUM_THREADS -n "$RANKS" "$GROOVE" sweep \
      --config "$OUT/$name.toml" --out "$OUT/$name" > /dev/null
  else
    "$GROOVE" sweep --config "$OUT/$name.toml" --out "$OUT/$name" --threads "$THREADS" --jobs "$JOBS" > /dev/null
  fi
  echo "$name $((SECONDS - t0)) s (threads $THREADS, jobs $JOBS, ranks ${RANKS:-1}, $(date -u +%FT%TZ))" >> "$OUT/wall_times.txt"
}
