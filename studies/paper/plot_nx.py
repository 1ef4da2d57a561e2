"""Fig. 14: S_c and mu_M against n_x from nx.sh.
  plot_nx.py [--reanalyse] OUT [OUT2 ...]   (each OUT/nx a sweep at one mesh; the picture goes
                                            to the first OUT)
  --reanalyse: mu_M and S_c from the stored traces by the solver's current rules, for run
  files written before the stick-slip analysis fixes of 0.1.0+c61b2b8 and +8f346ac."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import paperlib as pl

args = sys.argv[1:]
reanalyse = "--reanalyse" in args
args = [a for a in args if a != "--reanalyse"]
out = args[0]


def observables(r):
    if not reanalyse:
        return r.mu_M, r.S_c
    periodic = bool(r.summary["periodic"])
    mus, scs = pl.reanalyse(r)
    return pl.mean_over_last(mus, periodic), pl.mean_over_last(scs, periodic)


fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
summary = []
for k, d in enumerate(args):
    runs = pl.runs(os.path.join(d, "nx"))
    mu_s, mu_k = runs[0].num("mu_s"), runs[0].num("mu_k")
    dx = runs[0].num("dx")
    for p in sorted({r.num("pext") for r in runs}):
        rs = sorted([r for r in runs if r.num("pext") == p], key=lambda r: r.num("nx"))
        nx = [int(r.num("nx")) for r in rs]
        style = ("o-", "s--", "^:")[k % 3]
        label = "P_ext = %g, dx = %.4g" % (p, dx)
        obs = [observables(r) for r in rs]
        axes[0].plot(nx, [o[1] for o in obs], style, label=label)
        axes[1].plot(nx, [o[0] for o in obs], style, label=label)
        summary += [dict(pext=p, nx=n, dx=dx, mu_M=o[0], S_c=o[1], wall_s=float(r.summary["wall_s"]),
                         reanalysed=reanalyse) for n, r, o in zip(nx, rs, obs)]
axes[1].axhline(mu_s, ls=":", color="gray")
axes[1].axhline(mu_k, ls="--", color="gray")
axes[0].set(xlabel="n_x", ylabel="S_c", ylim=(0, 1.05))
for ax in axes:
    ax.set_xticks(sorted({d["nx"] for d in summary}))
axes[1].set(xlabel="n_x", ylabel="mu_M")
for ax in axes:
    ax.legend(fontsize=7)
fig.suptitle("Fig. 14: phi = 0.5, d = 0.5, L/H = 4", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig14_nx.png"), dpi=130)
with open(os.path.join(out, "nx_summary.json"), "w") as f:
    json.dump(summary, f, indent=2)
print(json.dumps(summary, indent=2))
