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
             "(passes) | face Newton s | solves s | wall s (less pauses) | peak MB (plan) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    any_run = False
    for f in sorted(glob.glob(os.path.join(out, "*.json"))):
        try:
            j = json.load(open(f))
        except ValueError:
            continue
        if "implicit" not in j:
            continue
        any_run = True
        i, mem, name = j["implicit"], j["memory"], os.path.basename(f)[:-5]
        stop = paused(out, name)
        sec = (lambda k: "%.0f" % i["seconds"][k]) if covers(j, stop) else (lambda k: "-")
        peaks = ", ".join("%.4f" % e["mu_peak"] for e in j.get("events", []))
        lines.append("| %s (%s) | %s | %s | %s | %d: %s | %d (%s) | %d (%d) | %s | %s | %.0f | %.0f (%.0f) |" % (
            name, i["face_solver"], j["threads"]["openmp"], mem["cache"], j["steps"],
            len(j.get("events", [])), peaks or "-", i["factorizations"], sec("factor"),
            i.get("reached_stages", 0), i.get("reach_iterations", 0), sec("newton"), sec("solve"),
            j["wall_s"] - stop, mem["peak_rss_mb"], mem["estimate_mb"]))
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


def paused(out, name):
    """Seconds a run spent stopped (SIGSTOP) for other work: pauses_NAME.txt in OUT, one
    line a pause, "label start end seconds s" (epoch seconds)."""
    f = os.path.join(out, "pauses_%s.txt" % name)
    if not os.path.exists(f):
        return 0.0
    return sum(float(line.split()[3]) for line in open(f) if line.strip())


def covers(j, stop):
    """Whether the seconds by phase cover the whole run: those of a run resumed from a
    checkpoint that did not carry them cover the resumed part only (the wall is the whole
    run's), and their columns stay empty."""
    return j["implicit"]["seconds"]["step"] - stop >= 0.9 * (j["wall_s"] - stop)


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
        # a pause leaves the wall and the step time; which part of a step it fell in is not
        # known, so s / factorization is an upper bound and the part besides a lower one
        stop = paused(out, os.path.basename(f)[:-5])
        wall = j["wall_s"] - stop
        per_factor = besides = None
        if covers(j, stop):
            per_factor = s["factor"] / max(i["factorizations"], 1)
            besides = (s["step"] - stop - s["factor"]) / steps
        rows.append((face_unknowns(div), div, steps, wall / steps, i["factorizations"], per_factor, besides, wall))
    if len(rows) < 2:
        return ""
    rows.sort()
    lines = ["| mesh | face unknowns n_t | steps | factorizations | wall s / step | s / factorization | "
             "s / step besides factorizations | wall s |", "|---|---|---|---|---|---|---|---|"]
    cell = lambda x, form: "-" if x is None else form % x
    for r in rows:
        lines.append("| `H/%d` | %d | %d | %d | %.3f | %s | %s | %.0f |" % (
            r[1], r[0], r[2], r[4], r[3], cell(r[5], "%.2f"), cell(r[6], "%.4f"), r[7]))

    def exponent(col):
        pts = [(r[0], r[col]) for r in rows if r[col] is not None]
        return "%.2f" % fit(*zip(*pts)) if len(pts) >= 2 else "-"
    lines.append("| fitted exponent of n_t | | | | %s | %s | %s | |" % (exponent(3), exponent(5), exponent(6)))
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
