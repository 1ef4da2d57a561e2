#!/usr/bin/env bash
# Regenerates tests/regression/data/golden_h4.json, the golden trace that
# test_golden_trace compares every build against: a short 3D run (the half block
# with one pillar, phi = 0.5, d = H/2, uniform H/4, three bulk slips, --tol 1e-4, one
# thread), its F_T/F_N(U) and S~(U) resampled on a uniform U grid, and its events.
# Run it (and commit the result, saying why) only when a change is meant to move
# the solution.
#   tests/regression/make_golden.sh [groove binary]
set -euo pipefail
cd "$(dirname "$0")/../.."
groove=${1:-./build/app/groove}
args="simulate --nx 1 --phi 0.5 --depth 0.5 --dx 0.25 --cycles 3 --u-max 0.2 --tol 1e-4"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
OMP_NUM_THREADS=1 "$groove" $args --out "$work/golden.h5" --json > "$work/golden.json"
/usr/bin/python3 - "$work" "$args" <<'PY'
import json, sys
import h5py
import numpy as np

work, args = sys.argv[1], sys.argv[2]
j = json.load(open(f"{work}/golden.json"))
with h5py.File(f"{work}/golden.h5", "r") as f:
    U, F, S = (f["timeseries/" + k][()] for k in ("U", "FT_FN", "S_tilde"))
events = [{"U": e["U"], "mu_peak": e["mu_peak"], "S_c": e["S_c"]} for e in j["events"]]
grid = np.linspace(0.0, events[-1]["U"], 401)
out = {
    "about": "golden trace of tests/regression/make_golden.sh; test_golden_trace runs args again "
             "(one thread) and compares",
    "args": args,
    "tolerances": {
        "event_U": 1e-3, "mu_peak": 5e-4, "S_c": 0.04, "FT_FN": 5e-4, "S_tilde_mean": 1.5e-3,
        "event_window": 1e-3},
    "tolerance_why": (
        "Measured on this run: round-off-sized changes (P_ext x (1 + 1e-13), double-precision "
        "solves) move the events' U by up to 1.8e-4 (relative), mu_peak by 1.6e-4, F_T/F_N away "
        "from the events by 1.1e-4 and S~ by 4.1e-4 on average (the step controller's choices "
        "shift); two threads give the same digits. A 1e-3 relative change of mu_K moves the "
        "events' U by 5.4e-3, mu_peak by 2.6e-3, F_T/F_N by 2.9e-3 and S~ by 2.6e-3 (mu_S, v_c, "
        "eta1 and P_ext by more). The tolerances sit between: event U 1e-3 and mu_peak 5e-4 "
        "(relative), F_T/F_N 5e-4 (absolute) and the mean |dS~| 1.5e-3 on the grid points "
        "farther than event_window in U from every event (in the drop itself U shifts make "
        "any pointwise difference large); S_c within 0.04, more than one contact node's "
        "share (1/32) and less than two. v_e's effect (2.6e-4 on mu_peak for 1e-3) is below "
        "the round-off band, by design of the regularisation."),
    "U": [float("%.10g" % x) for x in grid],  # 10 digits: far below every tolerance
    "FT_FN": [float("%.10g" % x) for x in np.interp(grid, U, F)],
    "S_tilde": [float("%.10g" % x) for x in np.interp(grid, U, S)],
    "events": events,
}
json.dump(out, open("tests/regression/data/golden_h4.json", "w"), indent=1)
print(f"{len(events)} events, mu_peak {[e['mu_peak'] for e in events]}")
PY
