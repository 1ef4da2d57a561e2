#!/usr/bin/python3
"""F_T/F_N and S~ against U/L from groove run files (the paper's Figs. 2 and 5).

    studies/fem/plot_trace.py RUN.h5 [RUN2.h5 ...] --out trace.png

Each run is one line, labelled with phi, d and its periodic mu_M; mu_S and mu_K
are marked, and every bulk slip's mu_peak is a dot.
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default="trace.png")
    a = ap.parse_args()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    mus = muk = None
    for path in a.runs:
        with h5py.File(path, "r") as f:
            p = f["parameters"].attrs
            ts = f["timeseries"]
            L = p["L"]
            U, F, S = ts["U"][:] / L, ts["FT_FN"][:], ts["S_tilde"][:]
            mu = f["summary"].attrs["mu_M"]
            ev = f["events"]
            label = f"phi={p['phi']:g}, d={p['depth']:g}, dx={p['dx']:.3g}: mu_M={mu:.4f}"
            line, = ax1.plot(U, F, lw=0.8, label=label)
            ax1.plot(ev["U_peak"][:] / L, ev["mu_peak"][:], "o", color=line.get_color(), ms=4)
            ax2.plot(U, S, lw=0.8, color=line.get_color())
            mus, muk = p["mu_s"], p["mu_k"]
    ax1.axhline(mus, ls=":", color="k", lw=0.8, label="mu_S")
    ax1.axhline(muk, ls="--", color="k", lw=0.8, label="mu_K")
    ax1.set_ylabel("F_T / F_N")
    ax1.legend(fontsize=8)
    ax2.set_ylabel("S~")
    ax2.set_xlabel("U / L")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(a.out)


if __name__ == "__main__":
    main()
