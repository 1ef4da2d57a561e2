#!/usr/bin/env bash
# The run-time-against-error benchmark, one command: the flat block (P_ext = 0.003,
# half model) to periodic stick-slip with the explicit reference and the implicit
# integrator on the same meshes, the implicit alone on finer uniform and graded
# meshes (graded: cells growing by 1.2 in z and y; gradedz: in z only, the contact
# face uniform at dx), then the table (Markdown) and the Pareto picture (PNG) of wall time
# against the mu_M error relative to the Richardson-extrapolated (or finest) value.
# Two lanes side by side, one thread per run: the explicit runs one after the other
# on one core, the implicit runs on the other, so every explicit/implicit ratio is
# measured on the same machine under the same load. Each run's summary is kept in
# $OUT/<integrator>_<dx>.json and not rerun, so a second call only redraws (delete a
# file to rerun it).
#   studies/fem/benchmark.sh [explicit dx list] [implicit-only dx list]
#   e.g. studies/fem/benchmark.sh "0.25 0.1666666667 0.125" "0.0833333333 0.0625"
set -euo pipefail
cd "$(dirname "$0")/../.."
groove=${GROOVE:-./build/app/groove}
out=${OUT:-out/benchmark}
both=${1:-"0.25 0.1666666667 0.125"}
fine=${2:-"0.0833333333 0.0625"}
mkdir -p "$out"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
run() {  # name, flags...
  local name=$1; shift
  [ -s "$out/$name.json" ] && return 0
  echo "benchmark: $name" >&2
  "$groove" simulate --phi 0 --cycles 8 --u-max 0.08 --out "$out/$name.h5" --json "$@" \
    > "$out/$name.json.tmp" 2> "$out/$name.log" && mv "$out/$name.json.tmp" "$out/$name.json"
}
explicit_lane() { for dx in $both; do run "explicit_$dx" --dx "$dx" --integrator explicit; done; }
implicit_lane() {
  for dx in $both; do run "implicit_$dx" --dx "$dx"; done
  for dx in $fine; do
    run "implicit_$dx" --dx "$dx"
    run "graded_$dx" --dx "$dx" --grading 1.2 --dx-max 0.25
    run "gradedz_$dx" --dx "$dx" --grading 1.2 --dx-max 0.25 --uniform-y  # z only: the face at dx
  done
}
explicit_lane & lane=$!
trap 'kill "$lane" 2> /dev/null || true' EXIT  # a failed implicit run stops both lanes
implicit_lane
wait "$lane"
/usr/bin/python3 studies/fem/pareto.py "$out" --out "$out/pareto.png" > "$out/table.md"
cat "$out/table.md"
