#!/usr/bin/env python3
"""The convergence study's analysis: per case and face resolution H/N every cycle's
peak, the first slip's peak, mu_M with its spread over the cycles, S_c, the period;
per quantity the observed order from the three finest meshes and the extrapolated
value with its error bar (Richardson where the three values are monotone and give an
order in [0.5, 6], otherwise the spread of the three, saying which).

  analyse.py --out OUT [--into DIR] N1 N2 ...
reads OUT/convergence_hN (and OUT/convergence_hN_tol4 where run; OUT/convergence_default,
the default mesh with --error-estimate, whose bar it checks against the extrapolated
value), writes
OUT/convergence/summary.json, table.md and convergence.png, and copies the first two
into DIR (the committed record) when given.
"""
import argparse
import json
import math
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paper"))
import paperlib as pl  # noqa: E402


def case_key(run):
    p = run.p
    phi = float(p["phi"])
    return (phi, float(p.get("depth", 0.0)) if phi > 0 else 0.0, int(p.get("nx", 1)) if phi > 0 else 1,
            float(p["pext"]), float(p["L"]))


def run_record(run, n):
    """One run's row: the per-cycle peaks and the statistics of mu_M over the cycles."""
    peaks = [float(x) for x in np.atleast_1d(run.events.get("mu_peak", []))]
    onsets = [float(x) for x in np.atleast_1d(run.events.get("U", []))]
    L = run.num("L")
    later = peaks[1:] if len(peaks) > 1 else peaks  # the first slip starts from the relaxed state
    period = float(np.mean(np.diff(onsets[1:]))) / L if len(onsets) >= 3 else None
    s = run.summary
    return dict(
        N=n, dx=1.0 / n, mesh="z-graded", tol=float(run.p["tol"]),
        mu_M=float(s["mu_M"]) if "mu_M" in s and np.isfinite(float(s["mu_M"])) else None,
        mu_M_mean=float(np.mean(later)) if later else None,
        mu_M_spread=float(np.max(later) - np.min(later)) if later else None,
        mu_first=peaks[0] if peaks else None,
        peaks=peaks,
        S_c=float(s["S_c"]) if "S_c" in s and np.isfinite(float(s["S_c"])) else None,
        periodic=bool(int(s.get("periodic", 0))),
        cycles=len(peaks),
        period_U_over_L=period,
        wall_s=float(s["wall_s"]) if "wall_s" in s else None,
        nodes=len(run.nodes) if run.nodes is not None else None,
        steps=int(s["steps"]) if "steps" in s else None,
    )


def observed_order(h, f):
    """Order p from three values f at mesh sizes h (coarse to fine), solving
    (f1 - f2) / (f2 - f3) = (h1^p - h2^p) / (h2^p - h3^p); None if not monotone."""
    d1, d2 = f[0] - f[1], f[1] - f[2]
    if d1 == 0 or d2 == 0 or (d1 > 0) != (d2 > 0):
        return None
    ratio = d1 / d2

    def g(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - ratio

    lo, hi = 0.05, 12.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def extrapolate(h, f):
    """The extrapolated value of the three finest (h, f), its error bar, order, method."""
    if len(f) < 3 or any(x is None for x in f[-3:]):
        vals = [x for x in f if x is not None]
        if len(vals) >= 2:
            return dict(value=vals[-1], error=abs(vals[-1] - vals[-2]), order=None,
                        method="difference of the two finest (fewer than three meshes)")
        return dict(value=vals[-1] if vals else None, error=None, order=None, method="one mesh")
    h3, f3 = h[-3:], f[-3:]
    p = observed_order(h3, f3)
    if p is not None and 0.5 <= p <= 6.0:
        ext = f3[2] + (f3[2] - f3[1]) / ((h3[1] / h3[2]) ** p - 1.0)
        # The bar: the Richardson correction itself, at least the last difference's
        # share that a 0.5-order error of it would leave (a safety factor 1.25 on both).
        return dict(value=ext, error=1.25 * abs(ext - f3[2]), order=p, method="richardson")
    # Not monotone (or an implausible order): the finest value, and the spread of the
    # three finest as its bar.
    return dict(value=f3[2], error=max(f3) - min(f3), order=p,
                method="spread of the three finest (not monotone)" if p is None
                else "spread of the three finest (order %.2f out of [0.5, 6])" % p)


def load(out, levels):
    cases = {}
    for n in levels:
        d = os.path.join(out, "convergence_h%d" % n)
        if not os.path.isdir(d):
            continue
        for run in pl.runs(d):
            cases.setdefault(case_key(run), []).append(run_record(run, n))
    tol4 = {}  # case -> the runs at tol / 4, by level
    for n in levels:
        d = os.path.join(out, "convergence_h%d_tol4" % n)
        if os.path.isdir(d):
            for run in pl.runs(d):
                tol4.setdefault(case_key(run), []).append(run_record(run, n))
    default = {}  # case -> its run on the default mesh with --error-estimate
    d = os.path.join(out, "convergence_default")
    if os.path.isdir(d):
        for run in pl.runs(d):
            default[case_key(run)] = run
    return cases, tol4, default


def error_bar_check(run, ext):
    """Does the default mesh's printed error bar cover its distance to the
    extrapolated value (itself uncertain by its own bar, which is not added)?"""
    s = run.summary
    mu, bar = float(s["mu_M"]), float(s.get("mu_M_error", float("nan")))
    c = dict(dx=run.num("dx"), dx_second=float(s["dx_second"]) if "dx_second" in s else None,
             mu_M=mu, mu_M_error=bar, mu_M_second=float(s["mu_M_second"]) if "mu_M_second" in s else None,
             periodic=bool(int(s.get("periodic", 0))), wall_s=float(s["wall_s"]) if "wall_s" in s else None)
    if ext["value"] is None or not np.isfinite(mu):
        return dict(c, distance=None, covered=None, verdict="no extrapolated value")
    c["distance"] = abs(mu - ext["value"])
    c["relative_distance"] = c["distance"] / abs(ext["value"])
    three = ext["method"] == "richardson" or ext["method"].startswith("spread")
    c["covered"] = bool(np.isfinite(bar) and c["distance"] <= bar)
    c["verdict"] = ("covered" if c["covered"] else "NOT covered") + (
        "" if three else " (against the finest mesh only: fewer than three meshes)")
    return c


def time_error(t, runs):
    """A tol / 4 run against the same level at the study's tolerance."""
    base = next((r for r in runs if r["N"] == t["N"]), None)

    def diff(q):
        return t[q] - base[q] if base and t[q] is not None and base[q] is not None else None
    return dict(N=t["N"], tol=t["tol"], mu_M=t["mu_M"], mu_first=t["mu_first"], periodic=t["periodic"],
                cycles=t["cycles"], wall_s=t["wall_s"], mu_M_difference=diff("mu_M"),
                mu_first_difference=diff("mu_first"))


def summarise(cases, tol4, default):
    out = []
    for key in sorted(cases):
        phi, depth, nx, pext, L = key
        runs = sorted(cases[key], key=lambda r: r["N"])
        h = [r["dx"] for r in runs]
        ext = {q: extrapolate(h, [r[q] for r in runs]) for q in ("mu_M", "mu_M_mean", "mu_first", "S_c")}
        c = dict(phi=phi, depth=depth, nx=nx, pext=pext, L=L, runs=runs,
                 extrapolated=dict(mu_M=ext["mu_M"]["value"], mu_M_error=ext["mu_M"]["error"],
                                   order=ext["mu_M"]["order"], method=ext["mu_M"]["method"]),
                 extrapolated_all=ext)
        c["time_error"] = [time_error(t, runs) for t in sorted(tol4.get(key, []), key=lambda r: r["N"])]
        if key in default:
            c["default_mesh"] = error_bar_check(default[key], ext["mu_M"])
        out.append(c)
    return out


def fmt(x, digits=4):
    return "-" if x is None else ("%.*f" % (digits, x))


def table(cases):
    lines = []
    for c in cases:
        name = "flat" if c["phi"] == 0 else "phi = d = %g, n_x = %d" % (c["phi"], c["nx"])
        lines.append("### %s, P_ext = %g, L = %g\n" % (name, c["pext"], c["L"]))
        lines.append("| face dx | nodes | mu_M | mean (spread) over cycles 2+ | first peak | S_c | "
                     "period U/L | cycles | periodic | wall s |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|")
        for r in c["runs"]:
            lines.append("| H/%d | %s | %s | %s (%s) | %s | %s | %s | %d | %s | %s |" % (
                r["N"], r["nodes"] or "-", fmt(r["mu_M"]), fmt(r["mu_M_mean"]), fmt(r["mu_M_spread"]),
                fmt(r["mu_first"]), fmt(r["S_c"], 3), fmt(r["period_U_over_L"], 5), r["cycles"],
                "yes" if r["periodic"] else "no", fmt(r["wall_s"], 0)))
        e = c["extrapolated_all"]
        lines.append("")
        for q, label in (("mu_M", "mu_M"), ("mu_M_mean", "mean of the peaks"),
                         ("mu_first", "first peak"), ("S_c", "S_c")):
            x = e[q]
            lines.append("* %s extrapolated: %s +- %s (order %s; %s)" % (
                label, fmt(x["value"]), fmt(x["error"]), fmt(x["order"], 2), x["method"]))
        for t in c["time_error"]:
            lines.append("* time error at H/%d: at tol %g mu_M is %s (%s from the study's tolerance), "
                         "the first peak %s (%s)" % (t["N"], t["tol"], fmt(t["mu_M"]), fmt(t["mu_M_difference"], 5),
                                                     fmt(t["mu_first"]), fmt(t["mu_first_difference"], 5)))
        m = c.get("default_mesh")
        if m:
            lines.append("* default mesh (dx %s, --error-estimate against dx %s): mu_M %s +- %s; distance to "
                         "the extrapolated value %s: %s" % (
                             fmt(m["dx"], 5), fmt(m["dx_second"], 5), fmt(m["mu_M"]), fmt(m["mu_M_error"]),
                             fmt(m["distance"]), m["verdict"]))
        lines.append("")
    return "\n".join(lines)


def plot(cases, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for c in cases:
        name = "flat" if c["phi"] == 0 else "phi=d=%g nx=%d" % (c["phi"], c["nx"])
        rs = [r for r in c["runs"] if r["mu_M"] is not None]
        if not rs:
            continue
        h = [r["dx"] for r in rs]
        line, = ax.plot(h, [r["mu_M"] for r in rs], "o-", label="%s, P=%g" % (name, c["pext"]))
        lo = [r["mu_M_mean"] - 0.5 * r["mu_M_spread"] for r in rs if r["mu_M_mean"] is not None]
        hi = [r["mu_M_mean"] + 0.5 * r["mu_M_spread"] for r in rs if r["mu_M_mean"] is not None]
        if len(lo) == len(h):
            ax.fill_between(h, lo, hi, color=line.get_color(), alpha=0.15)
        e = c["extrapolated"]
        three_meshes = e["method"] == "richardson" or e["method"].startswith("spread")
        if three_meshes:
            ax.errorbar([0.0], [e["mu_M"]], yerr=[e["mu_M_error"]], fmt="s", color=line.get_color(), capsize=3)
    ax.set_xlabel("face cell dx / H (0: extrapolated)")
    ax.set_ylabel("mu_M (band: spread of the peaks over cycles 2+)")
    ax.set_xlim(left=-0.005)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--into")
    ap.add_argument("levels", nargs="+", type=int)
    a = ap.parse_args()
    levels = sorted(a.levels)
    cases, tol4, default = load(a.out, levels)
    if not cases:
        sys.exit("convergence: no runs under %s" % a.out)
    summary = dict(about="mu_M against face cell size on the z-graded family (studies/convergence/run.sh)",
                   levels=levels, cases=summarise(cases, tol4, default))
    d = os.path.join(a.out, "convergence")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    with open(os.path.join(d, "table.md"), "w") as f:
        f.write(table(summary["cases"]))
    plot(summary["cases"], os.path.join(d, "convergence.png"))
    if a.into:
        for name in ("summary.json", "table.md", "convergence.png"):
            shutil.copy(os.path.join(d, name), os.path.join(a.into, name))
    print(table(summary["cases"]))


if __name__ == "__main__":
    main()
