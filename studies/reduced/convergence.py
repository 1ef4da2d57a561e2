#!/usr/bin/python3
"""Spatial and time-step convergence of the 1D reduced dynamics.

Runs `groove theory --simulate` from q_0 for 3 bulk slips and tabulates the first
cycle's peak F_T/F_N and S_onset (the S~ at which the slow precursor goes unstable,
to compare with S_c*), and the periodic mu_M and S_c (largest BRP extent), against
the number of elements N (adaptive steps) and against a fixed dt (N = 200).

    studies/reduced/convergence.py [--groove build/app/groove] > table.md
"""
import argparse
import json
import subprocess
import time


def run(groove, *args):
    t0 = time.time()
    out = subprocess.run([groove, "theory", "--simulate", "--cycles", "3", "--json", *args],
                         check=True, capture_output=True, text=True).stdout
    j = json.loads(out)
    return j, time.time() - t0


def row(label, j, wall):
    s = j["simulation"]
    e = s["events"]
    return (f"| {label} | {e[0]['mu_peak']:.5f} | {e[0]['S_onset']:.4f} | {s['mu_M']:.5f} | "
            f"{s['S_c']:.4f} | {s['steps']} | {wall:.2f} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--groove", default="build/app/groove")
    a = ap.parse_args()
    for phi in ("0", "0.5"):
        base, _ = run(a.groove, "--phi", phi, "--elements", "50")
        print(f"\n### phi = {phi}, d = 0.5, P_ext = 0.003: closed form S_c* = "
              f"{base['S_c_star']:.4f}, mu_M = {base['mu_M']:.5f}\n")
        print("| run | first peak F_T/F_N | first S_onset | mu_M (cycles 1-3) | S_c | steps | wall s |")
        print("|---|---|---|---|---|---|---|")
        for n in (50, 100, 200, 400, 800, 1600):
            j, w = run(a.groove, "--phi", phi, "--elements", str(n))
            print(row(f"N = {n}, adaptive tol 1e-4", j, w))
        for tol in ("1e-3", "1e-5"):
            j, w = run(a.groove, "--phi", phi, "--elements", "200", "--tol", tol)
            print(row(f"N = 200, adaptive tol {tol}", j, w))
        for dt in ("0.5", "0.2", "0.1", "0.05", "0.02", "0.01"):
            j, w = run(a.groove, "--phi", phi, "--elements", "200", "--dt", dt)
            print(row(f"N = 200, fixed dt = {dt}", j, w))


if __name__ == "__main__":
    main()
