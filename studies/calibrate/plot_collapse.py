#!/usr/bin/python3
"""FEM S_c and mu_M against kappa with the calibrated reduced model (the paper's
Figs. 10-11), from the JSON that `groove calibrate` writes.

    groove calibrate runs/*.h5 --out alpha.json
    studies/calibrate/plot_collapse.py alpha.json --out collapse.png

Points are the FEM measurements at kappa(phi, d; alpha) of the calibrated alpha
(one marker per phi, one colour per P_ext, error bars where the runs carry error
estimates); lines are S_c = min(S_c*, 1) and mu_M = mu_K + (mu_S - mu_K) S_c for
each P_ext. If the reduced model holds, the points collapse onto the lines.
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("calibration", help="alpha.json from groove calibrate")
    ap.add_argument("--out", default="collapse.png")
    a = ap.parse_args()
    with open(a.calibration) as f:
        c = json.load(f)

    fig, (ax_s, ax_m) = plt.subplots(1, 2, figsize=(11, 4.5))
    colours = {}
    for k, curve in enumerate(c["curves"]):
        label = f"P_ext = {curve['pext']:g}"
        if len(c["curves"]) > 1 and len({(x["L"], x["H"]) for x in c["curves"]}) > 1:
            label += f", L = {curve['L']:g}, H = {curve['H']:g}"
        colour = f"C{k}"
        colours[(curve["pext"], curve["L"], curve["H"])] = colour
        ax_s.plot(curve["kappa"], curve["S_c"], "-", color=colour, lw=1.2, label=label)
        ax_m.plot(curve["kappa"], curve["mu_M"], "-", color=colour, lw=1.2, label=label)

    markers = {}
    for p in c["points"]:
        colour = colours[(p["pext"], p["L"], p["H"])]
        marker = markers.setdefault(p["phi"], "osD^v<>ph*"[len(markers) % 10])
        for ax, key, err in ((ax_s, "S_c", "S_c_err"), (ax_m, "mu_M", "mu_M_err")):
            ax.errorbar(p["kappa"], p[key], yerr=p[err], fmt=marker, color=colour, mfc="none",
                        ms=6, capsize=2)
    for phi, marker in sorted(markers.items()):
        ax_s.plot([], [], marker, color="gray", mfc="none", label=f"FEM, phi = {phi:g}")

    mu_s, mu_k = c["friction"]["mu_s"], c["friction"]["mu_k"]
    ax_m.axhline(mu_s, ls=":", color="k", lw=0.8)
    ax_m.axhline(mu_k, ls="--", color="k", lw=0.8)
    lo, hi = c["ci95"]
    title = (f"alpha = {c['alpha']:.4g}, 95% [{lo:.4g}, {hi:.4g}], "
             f"{c['n_points']} points, fit {c['fit']}")
    fig.suptitle(title)
    ax_s.set_xlabel("kappa")
    ax_s.set_ylabel("S_c")
    ax_m.set_xlabel("kappa")
    ax_m.set_ylabel("mu_M")
    ax_s.set_xlim(left=0)
    ax_m.set_xlim(left=0)
    ax_s.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=130)
    print(a.out)


if __name__ == "__main__":
    main()
