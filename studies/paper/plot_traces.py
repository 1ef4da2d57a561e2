"""Figs. 2, 4, 5, 8 and 15 from the runs of traces.sh.
  plot_traces.py OUT      (reads OUT/traces, OUT/traces_snapshots and OUT/traces_fine, writes OUT/fig*.png,
                           OUT/fig4_precursor.gif and OUT/traces_summary.json)"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import numpy as np
from matplotlib import animation
from matplotlib.colors import ListedColormap

import paperlib as pl

out = sys.argv[1]
runs = {round(r.num("phi"), 6): r for r in pl.runs(os.path.join(out, "traces"))}
flat, grooved = runs[0.0], runs[0.5]
snap = pl.runs(os.path.join(out, "traces_snapshots"))[0]
mu_s, mu_k = flat.num("mu_s"), flat.num("mu_k")
L = flat.num("L")
summary = {}
# The convergence check (pass 3 of traces.sh): both designs on the finer mesh.
fine_dir = os.path.join(out, "traces_fine")
if os.path.isdir(fine_dir):
    for r in pl.runs(fine_dir):
        coarse = runs[round(r.num("phi"), 6)]
        summary["fine phi = %g" % r.num("phi")] = dict(
            dx=r.num("dx"), mu_M=r.mu_M, S_c=r.S_c, periodic=bool(r.summary["periodic"]),
            wall_s=float(r.summary["wall_s"]), dx_coarse=coarse.num("dx"),
            mu_M_change=(coarse.mu_M - r.mu_M) / r.mu_M, S_c_change=coarse.S_c - r.S_c)

# Fig. 2: F_T/F_N against U, mu_M of each design, mu_S and mu_K.
fig, ax = plt.subplots(figsize=(7, 4))
for r, lw, name in ((flat, 0.8, "phi = 0"), (grooved, 1.8, "phi = 0.5")):
    ax.plot(r.ts["U"] / L, r.ts["FT_FN"], lw=lw, label=name)
    ax.axhline(r.mu_M, lw=lw, color=ax.lines[-1].get_color(), ls="-", alpha=0.6)
    summary[name] = dict(mu_M=r.mu_M, S_c=r.S_c, cycles=int(r.summary["cycles"]),
                         periodic=bool(r.summary["periodic"]), peaks=list(map(float, r.events["mu_peak"])),
                         U_onsets_over_L=list(map(float, r.events["U"] / L)), wall_s=float(r.summary["wall_s"]))
ax.axhline(mu_s, ls=":", color="k", label="mu_S")
ax.axhline(mu_k, ls="--", color="k", label="mu_K")
U4 = pl.pick_snapshots(grooved)[0]
for k, u in enumerate(U4):
    ax.axvline(u / L, color="gray", lw=0.5)
    ax.text(u / L, 0.05, " U%d" % (k + 1), fontsize=7, color="gray")
ax.set(xlabel="U / L", ylabel="F_T / F_N", ylim=(0, 0.42),
       title="Fig. 2: P_ext = 0.003, d = 0.5 (dx = %.4g)" % flat.num("dx"))
ax.legend(fontsize=8, ncol=2, loc="lower right")
fig.tight_layout()
fig.savefig(os.path.join(out, "fig2_friction_trace.png"), dpi=130)

# Fig. 5: S~ against U, S_c, and the BRP peaks of the flat block (local maxima
# of S~ below 1 that drop by at least 0.02, in the cycles after the first).
fig, ax = plt.subplots(figsize=(7, 4))
for r, lw, name in ((flat, 0.8, "phi = 0"), (grooved, 1.8, "phi = 0.5")):
    ax.plot(r.ts["U"] / L, r.ts["S_tilde"], lw=lw, label=name)
    ax.axhline(r.S_c, lw=lw, color=ax.lines[-1].get_color(), alpha=0.6)
U, S = flat.ts["U"], flat.ts["S_tilde"]
first_end = flat.events["U"][0] if len(flat.events["U"]) else U[-1]
peaks = [i for i in range(1, len(S) - 1) if S[i] < 1 - 1e-9 and S[i] >= S[i - 1] and S[i] > S[i + 1]
         and U[i] > first_end and S[i] - S[i + 1:min(len(S), i + 400)].min() >= 0.02]
ax.plot(U[peaks] / L, S[peaks], "x", color="k", ms=4, label="BRP peaks (phi = 0)")
ax.set(xlabel="U / L", ylabel="S~", title="Fig. 5: precursor area (P_ext = 0.003, d = 0.5)")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig5_precursor_area.png"), dpi=130)

# The face maps: contact nodes at z = 0, mirrored about x = W/2 (half model).
contact = pl.ContactFace(snap)
nodes, face = snap.nodes, contact.index
W = snap.num("W")
x, y = contact.x, contact.y
tri = mtri.Triangulation(y, x)
# Triangles across a groove have no material: drop those wider than 1.6 dx in x
# (the face has x cells of dx; a graded mesh grows its y cells away from the plate).
dx = snap.num("dx")
t = tri.triangles
edge = np.max([np.abs(x[t[:, i]] - x[t[:, j]]) for i, j in ((0, 1), (1, 2), (2, 0))], axis=0)
tri.set_mask(edge > 1.6 * dx)
field = contact.field


V, ve = snap.num("V"), snap.num("ve")
cmap = ListedColormap(["#2b4c9b", "#b5d33d", "#f5e431"])  # static, v <= V, v > V


def classes(s):
    v = field(s, "slip_velocity")
    return np.where(v <= ve, 0, np.where(v <= V, 1, 2)).astype(float)


U1234, _ = pl.pick_snapshots(grooved)
def nearest(u):
    return min(snap.snapshots, key=lambda s: abs(s["U"] - u))
fig, axes = plt.subplots(4, 1, figsize=(7, 6.5), sharex=True)
for k, (ax, u) in enumerate(zip(axes, U1234)):
    s = nearest(u)
    ax.tripcolor(tri, classes(s), cmap=cmap, vmin=-0.5, vmax=2.5, shading="flat")
    ax.set(ylabel="x", aspect="equal", title="U%d/L = %.4g" % (k + 1, s["U"] / L))
axes[-1].set_xlabel("y (the plate pushes at y = 0)")
fig.suptitle("Fig. 4: slip velocity on the contact face (blue static, green v <= V, yellow v > V)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig4_slip_maps.png"), dpi=130)
summary["U1234_over_L"] = [float(u / L) for u in U1234]

# The animation of the last precursor and the bulk slip.
fig, ax = plt.subplots(figsize=(7, 2.2))
def frame(i):
    ax.clear()
    s = snap.snapshots[i]
    ax.tripcolor(tri, classes(s), cmap=cmap, vmin=-0.5, vmax=2.5, shading="flat")
    ax.set(aspect="equal", xlabel="y", ylabel="x", title="U/L = %.5f" % (s["U"] / L))
    return []
anim = animation.FuncAnimation(fig, frame, frames=len(snap.snapshots))
anim.save(os.path.join(out, "fig4_precursor.gif"), writer=animation.PillowWriter(fps=6))
plt.close(fig)

# Fig. 8: sigma_f / p and p at U_3.
s3 = nearest(U1234[2])
fig, axes = plt.subplots(2, 1, figsize=(7, 3.8), sharex=True)
r = field(s3, "sigma_f_over_p")
p = field(s3, "p")
m0 = axes[0].tripcolor(tri, r, cmap="viridis", vmin=0, vmax=mu_s, shading="gouraud")
fig.colorbar(m0, ax=axes[0], label="sigma_f / p")
m1 = axes[1].tripcolor(tri, p, cmap="magma", shading="gouraud")
fig.colorbar(m1, ax=axes[1], label="p")
for ax in axes:
    ax.set(aspect="equal", ylabel="x")
axes[1].set_xlabel("y")
fig.suptitle("Fig. 8: the contact face at U_3/L = %.4g (phi = 0.5, d = 0.5)" % (s3["U"] / L), fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig8_stress_maps.png"), dpi=130)
pext, phi = snap.num("pext"), snap.num("phi")
inner = (field(s3, "p") > 0)
yy = y
mid = inner & (yy > 0.25 * L) & (yy < 0.75 * L)
summary["fig8"] = dict(p_mean_middle_over_pext_over_1mphi=float(p[mid].mean() / (pext / (1 - phi))),
                       sigma_ratio_slipping_mean=float(r[(classes(s3) > 0) & inner].mean()) if ((classes(s3) > 0) & inner).any() else None,
                       sigma_ratio_static_mean=float(r[(classes(s3) == 0) & inner].mean()))

# Fig. 15: the y acceleration on the cross-section x = W/2 just before the bulk slip.
sec = np.nonzero(np.abs(nodes[:, 0] - 0.5 * W) < 1e-12)[0]
tri2 = mtri.Triangulation(nodes[sec, 1], nodes[sec, 2])
a = s3["acceleration"][sec, 1]
fig, ax = plt.subplots(figsize=(7, 2.6))
lim = np.abs(a).max() or 1.0
m = ax.tripcolor(tri2, a, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
ax.plot([0, 0], [0.5, 1.0], color="gray", lw=4)
fig.colorbar(m, ax=ax, label="d2u_y/dt2")
ax.set(aspect="equal", xlabel="y", ylabel="z",
       title="Fig. 15: x = W/2, U/L = %.4g (just before the bulk slip)" % (s3["U"] / L))
fig.tight_layout()
fig.savefig(os.path.join(out, "fig15_acceleration.png"), dpi=130)
za = np.abs(a)
summary["fig15"] = dict(share_of_abs_acceleration_below_z_half=float(za[nodes[sec, 2] < 0.5].sum() / max(za.sum(), 1e-300)))

with open(os.path.join(out, "traces_summary.json"), "w") as f:
    json.dump(summary, f, indent=2)
print(json.dumps(summary, indent=2))
