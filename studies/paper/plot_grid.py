"""Figs. 3, 6, 7, 10, 11 (L = 4) or 12, 13 (L = 2) from a grid sweep of grid.sh.
  plot_grid.py OUT NAME     (reads OUT/NAME, OUT/NAME_fine, OUT/NAME_alpha.json;
                             writes OUT/NAME_*.png and OUT/NAME_summary.json)"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import paperlib as pl

out, name = sys.argv[1], sys.argv[2]
runs = pl.runs(os.path.join(out, name))
fine = pl.runs(os.path.join(out, name + "_fine")) if os.path.isdir(os.path.join(out, name + "_fine")) else []
alpha_fit = None
af = os.path.join(out, name + "_alpha.json")
if os.path.isfile(af):
    with open(af) as f:
        alpha_fit = json.load(f).get("alpha")
L = runs[0].num("L")
mu_s, mu_k = runs[0].num("mu_s"), runs[0].num("mu_k")
pexts = sorted({r.num("pext") for r in runs})
phis = sorted({r.num("phi") for r in runs})
dx = runs[0].num("dx")
figs = {"L4": ("Fig. 3", "Fig. 6", "Fig. 7", "Fig. 10", "Fig. 11"), "L2": ("Fig. 13b", "Fig. 13a", "", "Fig. 12a", "Fig. 12b")}
tag = "L2" if abs(L - 2) < 1e-9 else "L4"


def by(p, phi):
    rs = [r for r in runs if r.num("pext") == p and r.num("phi") == phi]
    return sorted(rs, key=lambda r: r.num("depth"))


def vs_depth(quantity, ylabel, fname, title):
    fig, axes = plt.subplots(1, len(pexts), figsize=(5 * len(pexts), 3.8), squeeze=False)
    for ax, p in zip(axes[0], pexts):
        for phi in phis:
            rs = by(p, phi)
            if phi == 0:  # the flat block has no depth: a line across
                ax.axhline(getattr(rs[0], quantity), color="k", lw=0.8, label="phi = 0")
                continue
            ax.plot([r.num("depth") for r in rs], [getattr(r, quantity) for r in rs], "o-", label="phi = %g" % phi)
        if quantity == "mu_M":
            ax.axhline(mu_s, ls=":", color="gray")
            ax.axhline(mu_k, ls="--", color="gray")
        ax.set(xlabel="d / H", ylabel=ylabel, title="P_ext = %g" % p)
        ax.legend(fontsize=7)
    fig.suptitle("%s (L/H = %g, dx = %.4g, n_x = 1)" % (title, L, dx), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "%s_%s.png" % (name, fname)), dpi=130)


vs_depth("mu_M", "mu_M", "muM_d", figs[tag][0] + ": mu_M against d")
vs_depth("S_c", "S_c", "Sc_d", figs[tag][1] + ": S_c against d")

# Fig. 7: mu_M against S_c with eq. (muM_Sc).
fig, ax = plt.subplots(figsize=(5, 4))
for p, filled in zip(pexts, (True, False)):
    xs = [r.S_c for r in runs if r.num("pext") == p]
    ys = [r.mu_M for r in runs if r.num("pext") == p]
    ax.plot(xs, ys, "o", mfc=None if filled else "none", color="C0", label="P_ext = %g" % p)
s = np.linspace(0, 1, 50)
ax.plot(s, mu_k + (mu_s - mu_k) * s, "k-", lw=1, label="mu_K + (mu_S - mu_K) S_c")
ax.axhline(mu_s, ls=":", color="gray")
ax.axhline(mu_k, ls="--", color="gray")
ax.set(xlabel="S_c", ylabel="mu_M", title="%s: mu_M against S_c (L/H = %g)" % (figs[tag][2] or "mu_M-S_c", L))
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(out, "%s_muM_Sc.png" % name), dpi=130)

# Figs. 10, 11: against kappa with the closed form at alpha = 0.2 and calibrated.
for quantity, fname, title in (("S_c", "Sc_kappa", figs[tag][3]), ("mu_M", "muM_kappa", figs[tag][4])):
    fig, axes = plt.subplots(1, len(pexts), figsize=(5 * len(pexts), 3.8), squeeze=False)
    for ax, p in zip(axes[0], pexts):
        for alpha, style in ((0.2, "k-"), (alpha_fit, "r--")):
            if alpha is None:
                continue
            ks = [r_kappa for r_kappa in np.linspace(0, 0.8, 60)]
            f = pl.sc_closed_form if quantity == "S_c" else pl.mu_closed_form
            ax.plot(ks, [f(k, p, alpha, L=L) for k in ks], style, lw=1, label="closed form, alpha = %.3g" % alpha)
        for phi in phis:
            rs = by(p, phi)
            a = alpha_fit or 0.2
            ax.plot([pl.kappa(r.num("phi"), r.num("depth"), a) for r in rs], [getattr(r, quantity) for r in rs],
                    "o", label="phi = %g" % phi)
        ax.set(xlabel="kappa (alpha = %.3g)" % (alpha_fit or 0.2), ylabel=quantity, title="P_ext = %g" % p)
        ax.legend(fontsize=6)
    fig.suptitle("%s: %s against kappa (L/H = %g, dx = %.4g)" % (title, quantity, L, dx), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "%s_%s.png" % (name, fname)), dpi=130)

summary = {"dx": dx, "L": L, "alpha_calibrated": alpha_fit, "cases": [], "fine": []}
for r in runs:
    summary["cases"].append(dict(pext=r.num("pext"), phi=r.num("phi"), depth=r.num("depth"), mu_M=r.mu_M, S_c=r.S_c,
                                 periodic=bool(r.summary["periodic"]), cycles=int(r.summary["cycles"]),
                                 wall_s=float(r.summary["wall_s"])))
for r in fine:
    coarse = [c for c in runs if c.num("pext") == r.num("pext") and c.num("phi") == r.num("phi")
              and c.num("depth") == r.num("depth")]
    summary["fine"].append(dict(pext=r.num("pext"), phi=r.num("phi"), depth=r.num("depth"), dx=r.num("dx"),
                                mu_M=r.mu_M, S_c=r.S_c, mu_M_coarse=coarse[0].mu_M if coarse else None,
                                S_c_coarse=coarse[0].S_c if coarse else None, wall_s=float(r.summary["wall_s"])))
with open(os.path.join(out, name + "_summary.json"), "w") as f:
    json.dump(summary, f, indent=2)
print(json.dumps({k: summary[k] for k in ("dx", "L", "alpha_calibrated", "fine")}, indent=2))
