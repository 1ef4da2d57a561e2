#!/usr/bin/python3
"""Table and Pareto picture of wall time against mu_M error from benchmark runs.

    studies/fem/pareto.py DIR [--out pareto.png] [--reference MU]

DIR holds <integrator>_<dx>.json summaries (groove simulate --json). The error of
each mu_M is taken against --reference, else against the Richardson extrapolation
of the three finest uniform implicit meshes when they converge monotonically,
else against the finest uniform mesh (said so in the table).
"""
import argparse
import glob
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--out", default="pareto.png")
    ap.add_argument("--reference", type=float)
    a = ap.parse_args()
    runs = []
    for path in glob.glob(os.path.join(a.dir, "*.json")):
        name = os.path.basename(path)[:-5]
        kind, dx = name.split("_", 1)
        try:
            j = json.load(open(path))
        except ValueError:  # a run still writing its summary
            continue
        if j.get("mu_M") is None:
            continue
        imp = j.get("implicit", {})
        runs.append(dict(kind=kind, dx=float(dx), mu=j["mu_M"], Sc=j["S_c"], wall=j["wall_s"],
                         steps=j["steps"], cycles=j["cycles"], periodic=j["periodic"],
                         nodes=j["nodes"], cost=imp.get("step_cost_solves")))
    uni = sorted((r for r in runs if r["kind"] == "implicit"), key=lambda r: r["dx"])
    ref, how = a.reference, "given"
    if ref is None and len(uni) >= 3:
        h1, h2, h3 = uni[0], uni[1], uni[2]  # finest first
        d21, d32 = h2["mu"] - h1["mu"], h3["mu"] - h2["mu"]
        r = h2["dx"] / h1["dx"]
        if d21 * d32 > 0 and abs(d32) > abs(d21):
            p = math.log(abs(d32 / d21)) / math.log(r)
            ref = h1["mu"] - d21 / (r ** p - 1)
            how = f"Richardson from dx = {h1['dx']:.4g}, {h2['dx']:.4g}, {h3['dx']:.4g} (order {p:.2f})"
    if ref is None and uni:
        ref, how = uni[0]["mu"], f"finest uniform implicit mesh dx = {uni[0]['dx']:.4g} (no monotone convergence)"
    print(f"reference mu_M = {ref:.6f} ({how})\n")
    print("| integrator | H/dx | nodes | wall s | steps | cycles | steps per cycle | step cost in solves | "
          "periodic | mu_M | error vs reference | S_c |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(runs, key=lambda r: (r["kind"], -r["dx"])):
        r["err"] = abs(r["mu"] / ref - 1)
        cost = f"{r['cost']:.1f}" if r["cost"] else "-"
        print(f"| {r['kind']} | {1 / r['dx']:.0f} | {r['nodes']} | {r['wall']:.1f} | {r['steps']} | "
              f"{r['cycles']} | {r['steps'] / max(r['cycles'], 1):.0f} | {cost} | "
              f"{'yes' if r['periodic'] else 'no'} | {r['mu']:.5f} | {100 * r['err']:.2f}% | {r['Sc']:.3f} |")
    ratios = []
    for r in runs:
        if r["kind"] != "explicit":
            continue
        for i in runs:
            if i["kind"] == "implicit" and abs(i["dx"] - r["dx"]) < 1e-6:
                ratios.append((r["dx"], r["wall"] / i["wall"], i["mu"] / r["mu"] - 1))
    if ratios:
        print("\n| H/dx | explicit / implicit wall time | implicit mu_M - explicit |")
        print("|---|---|---|")
        for dx, q, d in sorted(ratios, key=lambda x: -x[0]):
            print(f"| {1 / dx:.0f} | {q:.1f}x | {100 * d:+.3f}% |")
        # Projection to the paper's H/48: a power law wall = C (H/dx)^p fitted (least
        # squares in log-log) to each integrator's uniform meshes.
        def fit(kind):
            pts = [(math.log(1 / r["dx"]), math.log(r["wall"])) for r in runs if r["kind"] == kind]
            if len(pts) < 2:
                return None
            mx = sum(x for x, _ in pts) / len(pts)
            my = sum(y for _, y in pts) / len(pts)
            p = sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)
            return p, math.exp(my - p * mx)
        fe, fi = fit("explicit"), fit("implicit")
        if fe and fi:
            we, wi = fe[1] * 48 ** fe[0], fi[1] * 48 ** fi[0]
            print(f"| 48 (projected) | {we / wi:.0f}x | - |")
            print(f"\nProjection: explicit wall ~ (H/dx)^{fe[0]:.2f}, implicit ~ (H/dx)^{fi[0]:.2f} "
                  f"(fits to the measured meshes) -> at H/48 explicit {we / 3600:.0f} h, implicit "
                  f"{wi / 3600:.1f} h per run on one core.")
    fig, ax = plt.subplots(figsize=(7, 5))
    for kind, m in (("explicit", "s"), ("implicit", "o"), ("graded", "^"), ("gradedz", "v")):
        pts = sorted((r for r in runs if r["kind"] == kind), key=lambda r: r["wall"])
        if not pts:
            continue
        ax.loglog([r["wall"] for r in pts], [max(r["err"], 1e-5) for r in pts], m + "-", label=kind)
        for r in pts:
            ax.annotate(f"H/{1 / r['dx']:.0f}", (r["wall"], max(r["err"], 1e-5)), fontsize=8,
                        xytext=(4, 4), textcoords="offset points")
    ax.set_xlabel("wall time to periodic stick-slip [s], 1 thread")
    ax.set_ylabel("|mu_M / reference - 1|")
    ax.set_title(f"flat block, P_ext = 0.003; reference {ref:.4f}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
