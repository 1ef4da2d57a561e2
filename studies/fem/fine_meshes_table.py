#!/usr/bin/env python3
"""The tables of studies/fem/fine_meshes.sh: memory plans and runs (markdown on stdout).
  fine_meshes_table.py OUT"""
import glob
import json
import math
import os
import re
import sys


def plans(out):
    rows = []
    for f in sorted(glob.glob(os.path.join(out, "plan_h*_*.txt"))):
        n, method = re.match(r"plan_h(\d+)_(\w+)\.txt", os.path.basename(f)).groups()
        text = open(f).read()
        m = re.search(r"(\d+) MB for the mesh and model, (\d+) MB for each of at least \d+ cached "
                      r"factorizations, (\d+) MB while one is made\).*?; (\d+) MB with its cache of (\d+)", text, re.S)
        wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", text)
        rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
        if m:
            base, factor, transient, full, cache = m.groups()
            rows.append((int(n), method, base, factor, transient, full, cache,
                         wall.group(1) if wall else "-", "%.0f" % (int(rss.group(1)) / 1024) if rss else "-"))
    if not rows:
        return ""
    lines = ["| mesh | face method | model MB | per cached factorization MB | while one is made MB | "
             "with a cache of 48 MB | mesh + relaxation wall | its peak MB |", "|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows):
        lines.append("| `H/%d` | %s | %s | %s | %s | %s | %s | %s |" % (r[0], r[1], r[2], r[3], r[4], r[5], r[7], r[8]))
    return "\n".join(lines)


def runs(out):
    lines = ["| run | threads | cache | steps | bulk slips, peaks | factorizations (s) | reached stages "
             "(passes) | face Newton s | solves s | wall s | peak MB (plan) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    any_run = False
    for f in sorted(glob.glob(os.path.join(out, "*.json"))):
        try:
            j = json.load(open(f))
        except ValueError:
            continue
        if "implicit" not in j:
            continue
        any_run = True
        i, mem = j["implicit"], j["memory"]
        peaks = ", ".join("%.4f" % e["mu_peak"] for e in j.get("events", []))
        lines.append("| %s (%s) | %s | %s | %s | %d: %s | %d (%.0f) | %d (%d) | %.0f | %.0f | %.0f | %.0f (%.0f) |" % (
            os.path.basename(f)[:-5], i["face_solver"], j["threads"]["openmp"], mem["cache"], j["steps"],
            len(j.get("events", [])), peaks or "-", i["factorizations"], i["seconds"]["factor"],
            i.get("reached_stages", 0), i.get("reach_iterations", 0), i["seconds"]["newton"], i["seconds"]["solve"], j["wall_s"],
            mem["peak_rss_mb"], mem["estimate_mb"]))
    return "\n".join(lines) if any_run else ""


def face_unknowns(div):
    """n_t of the half model's contact face at dx = H/div (L = 4H, half width H/2): three
    dofs a node, less u_y on the symmetry plane."""
    nx, ny = 4 * div + 1, div // 2 + 1
    return 3 * nx * ny - nx


def fit(xs, ys):
    """The least-squares exponent of y = c x^p."""
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def growth(out, threads):
    rows = []
    for f in glob.glob(os.path.join(out, "growth_h*.json")):
        div, t = re.match(r"growth_h(\d+)(?:_t(\d+))?\.json", os.path.basename(f)).groups()
        if int(t or 1) != threads:
            continue
        div = int(div)
        j = json.load(open(f))
        i, s = j["implicit"], j["implicit"]["seconds"]
        steps = i["accepted"]
        rows.append((face_unknowns(div), div, steps, j["wall_s"] / steps, i["factorizations"],
                     s["factor"] / max(i["factorizations"], 1), (s["step"] - s["factor"]) / steps, j["wall_s"]))
    if len(rows) < 2:
        return ""
    rows.sort()
    lines = ["| mesh | face unknowns n_t | steps | factorizations | wall s / step | s / factorization | "
             "s / step besides factorizations | wall s |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| `H/%d` | %d | %d | %d | %.3f | %.2f | %.4f | %.0f |" % (r[1], r[0], r[2], r[4], r[3], r[5], r[6], r[7]))
    n = [r[0] for r in rows]
    lines.append("| fitted exponent of n_t | | | | %.2f | %.2f | %.2f | |" % (
        fit(n, [r[3] for r in rows]), fit(n, [r[5] for r in rows]), fit(n, [r[6] for r in rows])))
    return "\n".join(lines)


def main():
    out = sys.argv[1]
    tables = [("Memory plans", plans(out)), ("Runs", runs(out)), ("Growth, one thread", growth(out, 1)),
              ("Growth, two threads", growth(out, 2))]
    for title, table in tables:
        if table:
            print("### %s\n\n%s\n" % (title, table))


if __name__ == "__main__":
    main()
