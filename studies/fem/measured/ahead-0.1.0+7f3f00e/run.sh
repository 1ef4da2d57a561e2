#!/bin/bash
# z-graded H/16, relaxation and 2 bulk slips, hodlr, cache 12, budget 720, 1 then 2 threads
for t in 1 2; do
  OMP_NUM_THREADS=$t /usr/bin/time -v groove simulate --phi 0 --uniform-y --grading 1.2 --dx-max 0.25 \
    --dx 0.0625 --cycles 2 --face-solver hodlr --cache 12 --reach-budget 720 --threads $t --json \
    --out h16_t$t.h5 > h16_t$t.json 2> h16_t$t.log
done
/usr/bin/python3 - <<'PY' > digits.txt
import h5py, numpy as np
a, b = (h5py.File(f, "r")["timeseries"] for f in ("h16_t1.h5", "h16_t2.h5"))
print("traces on 1 and 2 threads: " + ("the same to the bit" if all(np.array_equal(a[k][:], b[k][:]) for k in a) else "DIFFERENT"), "(%d samples)" % len(a["t"]))
PY
