"""The stress-matrix table (markdown) from a stress sweep directory.
  table.py OUT     (OUT/index.csv and OUT/runs/*.h5 from studies/stress/run.sh)"""
import math
import os
import sys

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paper"))
import paperlib  # noqa: E402  (the sweep-index reader)

out = sys.argv[1]
rows = paperlib.index(out)


def summary(path):
    with h5py.File(path, "r") as h:
        s = paperlib.attrs(h, "summary")
        finite = all(bool(h["timeseries"][k][()].size == 0 or
                          math.isfinite(float(abs(h["timeseries"][k][()]).max())))
                     for k in ("FT_FN", "S_tilde", "v_max"))
    return s, finite


print("| case | outcome | cycles | mu_M | S_c | energy residual | contact work | steps | wall s |")
print("|---|---|---|---|---|---|---|---|---|")
ref = None
results = {}
for r in rows:
    path = r["path"]
    if not os.path.isfile(path):
        print("| %s | no run file (%s) | | | | | | | |" % (r.get("label", r["case"]), r["status"]))
        continue
    s, finite = summary(path)
    mu = float(s["mu_M"])
    results[r.get("label")] = mu
    outcome = s["stop_reason"] + ("" if finite else " -- NON-FINITE VALUES")
    if s.get("energy_warning"):
        outcome += "; diagnosed: " + s["energy_warning"]
    print("| %s | %s | %d%s | %s | %s | %.1e | %.1e | %d | %.1f |" % (
        r.get("label", r["case"]), outcome, int(s["cycles"]), " (periodic)" if int(s["periodic"]) else "",
        "%.5f" % mu if math.isfinite(mu) else "-", "%.4f" % float(s["S_c"]) if math.isfinite(float(s["S_c"])) else "-",
        float(s["energy_residual"]), float(s["work_contact"]) / max(abs(float(s["work_plate"])), 1e-300),
        int(s["steps"]), float(s["wall_s"])))
ref = results.get("reference")
if ref is not None:
    print()
    for lab in ("tol = 1e-1", "tol = 1e-5"):
        if lab in results and math.isfinite(results[lab]):
            print("mu_M at %s differs from tol = 1e-3 by %.2e (relative)." % (lab, abs(results[lab] - ref) / ref))
