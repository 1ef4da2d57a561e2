#!/usr/bin/env bash
# Fine meshes on this machine: the flat block's z-graded family (--uniform-y, grading
# 1.2 up to H/4), half model, P_ext = 0.003, through the relaxation and the first
# CYCLES bulk slips. Parts (PARTS, default "plans reach h24"):
#   plans   the memory plan of H/24, H/32, H/48 with both face methods (the run is
#           refused by --memory-limit 1 after its mesh and relaxation, and prints it)
#   reach   z-graded H/16, 1,500 steps, --cache 8, dense: every rung factorized
#           (--reach 0) against reached from a neighbour (--reach 2), side by side
#   h24     z-graded H/24, dense against hodlr, side by side, 9,000 MB each
#   h32     z-graded H/32, hodlr, 2 threads, 12,000 MB
#   h48     z-graded H/48 (the paper's face), hodlr, 2 threads, 20,000 MB
#   threads z-graded H/THREADS_N (default 32), hodlr, the first THREADS_STEPS (1,000)
#           steps on 1 and on 2 threads, one after the other (nothing beside them),
#           and whether their traces agree to the bit
#   growth  z-graded H/N for N in GROWTH_LEVELS (default "12 16 24 32"), hodlr,
#           GROWTH_THREADS (default 1) threads, the first GROWTH_STEPS (1,000) steps, one
#           after the other: the cost per step against the face size, with fitted
#           exponents (H/32 is the threads part's run on as many threads: the same
#           command; H/48 gets the h48 part's 20,000 MB)
# The runs whose cache is cut to fit (h32, h48, threads) reach rungs from their
# neighbours with --reach-budget REACH_BUDGET (default 720: docs/performance.md, "The
# reach budget").
# Every run checkpoints; the script started again skips finished runs and resumes the
# others from their checkpoints. A run stopped (SIGSTOP) for other work lists its pauses
# in OUT/pauses_NAME.txt, one a line, "label start end seconds s" (epoch seconds): the
# tables take them off its wall. Writes OUT/*.json (and the run files in OUT/runs/,
# which the measured record leaves out) and OUT/summary.md.
#   studies/fem/fine_meshes.sh [OUT]     (default studies/fem/measured/fine-meshes-VERSION)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
GROOVE="${GROOVE:-$ROOT/build/app/groove}"
PARTS="${PARTS:-plans reach h24}"
CYCLES="${CYCLES:-2}"
version="$("$GROOVE" --version | awk '{print $2}')"
OUT="${1:-$ROOT/studies/fem/measured/fine-meshes-$version}"
mkdir -p "$OUT"
MESH=(--phi 0 --uniform-y --grading 1.2 --dx-max 0.25)
PY="${PYTHON:-/usr/bin/python3}"  # (Debian's, with h5py: install-deps)
REACH=(--reach-budget "${REACH_BUDGET:-720}")
dx() { "$PY" -c "print(repr(1.0 / $1))"; }

# run NAME THREADS ARGS...: one simulate into OUT/NAME.{h5,json}, resumed if it was cut
run() {
  local name="$1" threads="$2"
  shift 2
  [ -s "$OUT/$name.json" ] && { echo "$name: done" >&2; return 0; }
  local resume=()
  mkdir -p "$OUT/runs"
  [ -f "$OUT/runs/$name.h5.ckpt" ] && resume=(--resume "$OUT/runs/$name.h5")
  echo "$name ..." >&2
  OMP_NUM_THREADS="$threads" /usr/bin/time -v "$GROOVE" simulate "$@" "${resume[@]}" \
    --checkpoint-every 300 --out "$OUT/runs/$name.h5" --json > "$OUT/$name.json.part" 2> "$OUT/$name.log"
  mv "$OUT/$name.json.part" "$OUT/$name.json"
}

for part in $PARTS; do
  case "$part" in
    plans)
      mkdir -p "$OUT/runs"
      for n in 24 32 48; do
        for m in dense hodlr; do
          f="$OUT/plan_h${n}_$m.txt"
          [ -s "$f" ] && continue
          OMP_NUM_THREADS=1 /usr/bin/time -v "$GROOVE" simulate "${MESH[@]}" --dx "$(dx $n)" --face-solver $m \
            --memory-limit 1 --out "$OUT/runs/plan.h5" > /dev/null 2> "$f" || true
        done
      done ;;
    reach)
      for r in 0 2; do
        run "h16_cache8_reach$r" 1 "${MESH[@]}" --dx "$(dx 16)" --cycles "$CYCLES" --max-steps 1500 \
          --cache 8 --reach $r --face-solver dense &
      done
      wait ;;
    h24)
      for m in dense hodlr; do
        run "h24_$m" 1 "${MESH[@]}" --dx "$(dx 24)" --cycles "$CYCLES" --memory-limit 9000 --face-solver $m &
      done
      wait ;;
    h32) run h32_hodlr 2 "${MESH[@]}" --dx "$(dx 32)" --cycles "$CYCLES" --memory-limit 12000 --face-solver hodlr \
           "${REACH[@]}" ;;
    h48) run h48_hodlr 2 "${MESH[@]}" --dx "$(dx 48)" --cycles 3 --memory-limit 20000 --face-solver hodlr \
           "${REACH[@]}" ;;
    threads)
      n="${THREADS_N:-32}" steps="${THREADS_STEPS:-1000}"
      for t in 1 2; do
        run "threads_h${n}_t$t" $t "${MESH[@]}" --dx "$(dx "$n")" --max-steps "$steps" --memory-limit 12000 \
          --face-solver hodlr --threads $t "${REACH[@]}"
      done
      "$PY" - "$OUT/runs/threads_h${n}_t1.h5" "$OUT/runs/threads_h${n}_t2.h5" > "$OUT/threads_h${n}_digits.txt" <<'PY'
import sys, h5py, numpy as np
a, b = (h5py.File(f, "r")["timeseries"] for f in sys.argv[1:3])
same = all(np.array_equal(a[k][:], b[k][:]) for k in a)
print("traces on 1 and 2 threads: " + ("the same to the bit" if same else "DIFFERENT"), "(%d samples)" % len(a["t"]))
PY
      cat "$OUT/threads_h${n}_digits.txt" ;;
    growth)
      steps="${GROWTH_STEPS:-1000}" t="${GROWTH_THREADS:-1}"
      for n in ${GROWTH_LEVELS:-12 16 24 32}; do
        name="growth_h$n"
        [ "$t" = 1 ] || name="growth_h${n}_t$t"
        if [ "$n" = "${THREADS_N:-32}" ] && [ "$steps" = "${THREADS_STEPS:-1000}" ] && [ -s "$OUT/threads_h${n}_t$t.json" ]; then
          cp "$OUT/threads_h${n}_t$t.json" "$OUT/$name.json"
          continue
        fi
        limit=12000
        [ "$n" -le 32 ] || limit=20000  # H/48: the memory of the h48 part
        run "$name" "$t" "${MESH[@]}" --dx "$(dx "$n")" --max-steps "$steps" --memory-limit $limit \
          --face-solver hodlr --threads "$t" "${REACH[@]}"
      done ;;
    *) echo "fine_meshes: unknown part '$part' (plans reach h24 h32 h48 threads growth)" >&2; exit 2 ;;
  esac
done
rm -f "$OUT/runs/plan.h5"
"$PY" "$ROOT/studies/fem/fine_meshes_table.py" "$OUT" | tee "$OUT/summary.md"
