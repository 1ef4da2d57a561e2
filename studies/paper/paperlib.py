"""Shared helpers of the paper studies: run files, sweep indices, the closed form.

Also a small command line used by the study scripts:
  paperlib.py run-of SWEEP_DIR key=value ...   the run file of the matching case
  paperlib.py pick-snapshots RUN.h5            U_1..U_4 and animation frames (comma list)
  paperlib.py cases key=v1,v2 ...              [[case]] tables of the product; phi = 0
                                               once per other values (it has no depth)
"""
import csv
import math
import os
import sys

import h5py
import numpy as np

# Paper defaults (DESIGN.md section 1), used by the closed form.
PAPER = dict(E=1.0, nu=0.34, rho=1.0, eta1=2.83, eta2=2.83, mu_s=0.38, mu_k=0.1,
             vc=4.81e-4, H=1.0, L=4.0, W=1.0)


def attrs(h5, group):
    """A group's attributes by their schema-2 keys (underscores); schema-1 files (no
    /@schema_version) had hyphenated keys and fixed-length strings (bytes in h5py)."""
    return {k.replace("-", "_"): (v.decode() if isinstance(v, bytes) else v) for k, v in h5[group].attrs.items()}


class Run:
    """One run file: parameters, summary, time series, events, snapshots."""

    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            self.p = attrs(f, "/parameters")
            self.summary = attrs(f, "/summary")
            self.ts = {k: f["timeseries"][k][()] for k in f["timeseries"]}
            self.events = {k: f["events"][k][()] for k in f["events"]}
            self.nodes = f["mesh/nodes"][()] if "mesh" in f else None
            self.snapshots = []
            if "fields" in f:
                for k in sorted(f["fields"], key=int):
                    g = f["fields"][k]
                    s = {n: g[n][()] for n in g}
                    s["t"], s["U"] = float(g.attrs["t"]), float(g.attrs["U"])
                    self.snapshots.append(s)

    def num(self, key):
        return float(self.p[key.replace("-", "_")])

    @property
    def mu_M(self):
        return float(self.summary["mu_M"])

    @property
    def S_c(self):
        return float(self.summary["S_c"])


def index(sweep_dir):
    """Rows of a sweep's index.csv with the run file resolved (result columns last)."""
    rows = []
    with open(os.path.join(sweep_dir, "index.csv")) as f:
        reader = csv.reader(f)
        header = next(reader)
        for row in reader:
            r = dict(zip(header, row))
            # status and run file are the last two columns (also in indices of
            # groove 0.1.0+595d346, which left commas in list values unquoted)
            r["status"], r["run_file"] = row[-2], row[-1]
            r["path"] = os.path.join(sweep_dir, r["run_file"])
            rows.append(r)
    return rows


def runs(sweep_dir):
    """The finished runs of a sweep (those of its runs/ folder while it has no index yet)."""
    if not os.path.isfile(os.path.join(sweep_dir, "index.csv")):
        import glob
        return [Run(p) for p in sorted(glob.glob(os.path.join(sweep_dir, "runs", "*.h5")))]
    return [Run(r["path"]) for r in index(sweep_dir) if r["status"] in ("done", "cached")]


class ContactFace:
    """A run's contact nodes (z = 0), mirrored about x = W/2 for a half model, so that
    maps and means cover the whole face: x, y per node and field(snapshot, name)."""

    def __init__(self, run):
        nodes = run.nodes
        self.index = np.nonzero(np.abs(nodes[:, 2]) < 1e-12)[0]
        W = run.num("W")
        x, y = nodes[self.index, 0], nodes[self.index, 1]
        half = not int(run.p.get("full", 0))
        self.mirror = np.nonzero(x < 0.5 * W - 1e-9)[0] if half else np.array([], dtype=int)
        self.x = np.concatenate([x, W - x[self.mirror]])
        self.y = np.concatenate([y, y[self.mirror]])

    def field(self, snapshot, name):
        """A snapshot's field on the face (the first component of a vector field)."""
        v = snapshot[name]
        v = v[self.index, 0] if v.ndim == 2 else v[self.index]
        return np.concatenate([v, v[self.mirror]])


def kappa(phi, d, alpha, H=1.0):
    return phi * d / (alpha * H) if d <= alpha * H else phi


def sc_closed_form(kap, pext, alpha, L=4.0, **kw):
    """S_c = min(S_c*, 1), the paper's closed form (eq. after sc_ver1)."""
    c = dict(PAPER, **kw)
    E1 = c["E"] / ((1 + c["nu"]) * (1 - c["nu"]))
    eta_t = c["eta1"] * (c["eta1"] + 2 * c["eta2"]) / (c["eta1"] + c["eta2"])
    rE = math.sqrt(c["rho"] * E1)
    k = (c["mu_s"] - c["mu_k"]) / (1 - kap) * pext * eta_t / (c["vc"] * alpha * c["H"])
    s = math.pi * eta_t / (L * (-rE + math.sqrt(rE * rE + k)))
    return min(s, 1.0)


def mu_closed_form(kap, pext, alpha, L=4.0, **kw):
    c = dict(PAPER, **kw)
    return c["mu_k"] + (c["mu_s"] - c["mu_k"]) * sc_closed_form(kap, pext, alpha, L, **kw)


def reanalyse(run, full_tol=1e-9, rearm=0.5, drop=0.02):
    """(mu_peak, S_c) per cycle from a run's stored trace by the rules of
    solver/stick_slip.cpp since 0.1.0+8f346ac, one pass as StickSlipAnalysis::add:
    mu_peak over the quasi-static samples (v_max <= 5 V; all samples if a cycle has
    none), BRP peaks with hysteresis `drop` on both sides, S_onset at the last slow
    sample. For run files written before those rules. The trace keeps a sample when
    S~ moved by 0.005 or F_T/F_N by 1e-3 (or U moved), so the values agree with the
    solver's to about that (measured: S_c exactly on 51 of the 52 runs of the paper
    studies and by 0.003 on the other; by 0.001-0.006 on four graded-H/24 runs, whose
    finer S~ steps the 0.005 sampling blurs; mu_M within 0.05% on all)."""
    S, v, F = run.ts["S_tilde"], run.ts["v_max"], run.ts["FT_FN"]
    v_rapid = 5 * run.num("V")
    mus, scs = [], []
    in_slip, seeking, run_max, run_min, max_peak, last_slow = False, False, 0.0, 0.0, 0.0, 0.0
    mu_peak = peak_any = -np.inf
    for s, vm, f in zip(S, v, F):
        if not in_slip:
            peak_any = max(peak_any, f)
            if vm <= v_rapid:
                mu_peak = max(mu_peak, f)
            if s >= 1 - full_tol:
                in_slip = True
                mus.append(mu_peak if mu_peak > -np.inf else peak_any)
                scs.append(max(max_peak, last_slow))
                continue
            if seeking:
                if s > run_max:
                    run_max = s
                elif s < run_max - drop:
                    max_peak, seeking, run_min = max(max_peak, run_max), False, s
            elif s < run_min:
                run_min = s
            elif s > run_min + drop:
                seeking, run_max = True, s
            if vm <= v_rapid:
                last_slow = s
        elif s < rearm:  # re-stuck: this sample opens the next cycle
            in_slip, seeking, run_min, max_peak, last_slow = False, False, s, 0.0, s
            mu_peak, peak_any = (f if vm <= v_rapid else -np.inf), f
    return np.array(mus), np.array(scs)


def mean_over_last(values, periodic, n=3):
    """The solver's mean: the last n cycles when periodic, else the last n + 1 after the first."""
    k = n if periodic else min(n + 1, len(values) - 1)
    return float(np.mean(values[-k:])) if k >= 1 else float(values[-1])


def pick_snapshots(run):
    """U_1..U_4 of the last cycle (as in the paper's Fig. 4) and animation frames.
    U_1: S~ first reaches 0.05 after the surface re-stuck (S~ at its least); U_3:
    the last quasi-static sample before the bulk slip (v_max <= V); U_2 midway;
    U_4: the middle of the bulk slip (S~ = 1)."""
    U, S, vmax = run.ts["U"], run.ts["S_tilde"], run.ts["v_max"]
    ev = run.events["U"]
    if len(ev) < 2:
        raise SystemExit("pick-snapshots: %s has fewer than 2 bulk slips" % run.path)
    V = run.num("V")
    on = int(np.searchsorted(U, ev[-1]))
    prev = int(np.searchsorted(U, ev[-2]))
    restuck = prev + int(np.argmin(S[prev:on]))  # the surface fully re-stuck
    i1 = restuck + int(np.argmax(S[restuck:on] >= 0.05))
    slow = np.nonzero(vmax[i1:on] <= V)[0]
    i3 = i1 + int(slow[-1]) if len(slow) else on - 1
    full = np.nonzero(S[on:] >= 1 - 1e-9)[0]
    iend = on + int(full[-1]) if len(full) else on
    # the S~ = 1 stretch right after the onset
    stretch = on
    while stretch + 1 < len(S) and S[stretch + 1] >= 1 - 1e-9:
        stretch += 1
    U1, U3 = U[i1], U[i3]
    U4 = 0.5 * (U[on] + U[stretch])
    U2 = 0.5 * (U1 + U3)
    frames = list(np.linspace(U1, U3, 24, endpoint=False)) + list(np.linspace(U3, U[stretch], 24))
    return [U1, U2, U3, U4], sorted(set(frames + [U1, U2, U3, U4]))


def main(argv):
    if argv[:1] == ["run-of"]:
        want = dict(a.split("=", 1) for a in argv[2:])
        for r in index(argv[1]):
            run = Run(r["path"])
            if all(abs(run.num(k) - float(v)) < 1e-12 for k, v in want.items()):
                print(r["path"])
                return 0
        raise SystemExit("run-of: no case with %s in %s" % (want, argv[1]))
    if argv[:1] == ["pick-snapshots"]:
        _, frames = pick_snapshots(Run(argv[1]))
        print(",".join(repr(float(u)) for u in frames))
        return 0
    if argv[:1] == ["cases"]:
        import itertools
        keys, lists = [], []
        for a in argv[1:]:
            k, v = a.split("=", 1)
            keys.append(k)
            lists.append(v.split(","))
        seen = set()
        for combo in itertools.product(*lists):
            c = dict(zip(keys, combo))
            if float(c.get("phi", 1)) == 0 and "depth" in c:
                c["depth"] = lists[keys.index("depth")][-1]  # the flat block: one depth
                sig = tuple(sorted(c.items()))
                if sig in seen:
                    continue
                seen.add(sig)
            print("[[case]]")
            for k in keys:
                print("%s = %s" % (k, c[k]))
        return 0
    raise SystemExit(__doc__)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
