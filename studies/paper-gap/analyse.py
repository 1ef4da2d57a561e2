"""The variant table of studies/paper-gap (variants.sh).

  analyse.py run-of SWEEP_DIR LABEL PHI PEXT    the run file of that case
  analyse.py runs-of SWEEP_DIR LABEL            the run files of a variant, one a line
  analyse.py u3 RUN.h5                          U_3 of the run's last cycle (Fig. 4's rule)
  analyse.py table OUT.json U3_DIR SWEEP_DIR... [--alpha DIR]
                                                the tables (markdown on stdout) and their JSON;
                                                DIR holds calibrate's JSON per variant

Per run, from its stored trace: mu_M and S_c (the solver's), mu_max (the paper's
definition: the largest F_T/F_N of each cycle before its bulk slip over every
sample, rapid ones included, where the solver takes the quasi-static samples only),
and the least F_T/F_N between one bulk slip's onset and the next (the minimum after
a slip, Fig. 2), and S_c's two halves (S~ at the onset's last slow sample, the
largest BRP peak), each a mean over the cycles the solver averages. (The trace keeps a
sample when F_T/F_N moves by 1e-3, so mu_max and the minimum are good to about that.) Per variant and
pressure, the slope of mu_M against S_c through the flat and the grooved block
(the paper's eq. (muM_Sc): mu_S - mu_K = 0.28). From the U_3 snapshot of phi = d =
0.5 at P_ext = 0.003: sigma_f / p averaged over the static (v <= v_e) and the
slipping contact nodes (Fig. 8).
"""
import json
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "paper"))
import paperlib as pl  # noqa: E402

MU_S, MU_K = 0.38, 0.1


def cycle_stats(run):
    """(mu_max, minimum after the slip) per cycle from the trace."""
    U, F = run.ts["U"], run.ts["FT_FN"]
    onsets = list(run.events["U"])
    mu_max, lows = [], []
    start = 0
    for k, u_on in enumerate(onsets):
        on = int(np.searchsorted(U, u_on))
        mu_max.append(float(F[start:on + 1].max()))
        nxt = int(np.searchsorted(U, onsets[k + 1])) if k + 1 < len(onsets) else len(U)
        lows.append(float(F[on:nxt].min()))
        # the next cycle starts where F_T/F_N is least (the surface re-stuck)
        start = on + int(np.argmin(F[on:nxt]))
    return np.array(mu_max), np.array(lows)


def run_row(run):
    periodic = bool(int(run.summary.get("periodic", 0)))
    mu_max, lows = cycle_stats(run)
    row = dict(mu_M=run.mu_M, S_c=run.S_c, periodic=periodic, cycles=len(mu_max),
               wall_s=float(run.summary.get("wall_s", float("nan"))))
    if len(mu_max):
        row["mu_max"] = pl.mean_over_last(mu_max, periodic)
        # S_c by either half of the BRP rule: the onset's slow extent, the largest BRP peak
        row["S_onset"] = pl.mean_over_last(np.asarray(run.events["S_onset"]), periodic)
        row["S_brp_max"] = pl.mean_over_last(np.asarray(run.events["S_brp_max"]), periodic)
        # the last cycle's trace may end inside its slip: minima of complete cycles only
        row["min_after_slip"] = pl.mean_over_last(lows[:-1] if len(lows) > 1 else lows, periodic)
    return row


def face_stress(run):
    """sigma_f / p over the static and the slipping contact nodes at the run's one snapshot."""
    s = run.snapshots[-1]
    nodes = run.nodes
    contact = pl.ContactFace(run)
    v, r, p = (contact.field(s, n) for n in ("slip_velocity", "sigma_f_over_p", "p"))
    y = contact.y
    closed = p > 0
    static = closed & (v <= run.num("ve"))
    slipping = closed & (v > run.num("ve"))
    opened = ~closed
    # tributary areas (a third of each contact triangle), mirrored like the fields
    with h5py.File(run.path, "r") as f:
        cells = f["mesh/cells"][()]
    on_face = np.zeros(len(nodes), bool)
    on_face[contact.index] = True
    area = np.zeros(len(nodes))
    for tet in cells:
        for drop in range(4):
            tri = np.delete(tet, drop)
            if on_face[tri].all():
                a, b, c = nodes[tri]
                area[tri] += 0.5 * np.linalg.norm(np.cross(b - a, c - a)) / 3
    area = contact.field({"area": area}, "area")
    return dict(U3=s["U"], open_area_share=float(area[opened].sum() / area.sum()),
                sigma_static=float(r[static].mean()) if static.any() else None,
                sigma_slip=float(r[slipping].mean()) if slipping.any() else None,
                static_fraction=float(static.sum() / max(closed.sum(), 1)),
                open_nodes=int(opened.sum()), contact_nodes=int(len(p)),
                open_y_max=float(y[opened].max()) if opened.any() else None)


def variant_rows(sweep_dir):
    rows = {}
    for r in pl.index(sweep_dir):
        if r["status"] not in ("done", "cached"):
            continue
        run = pl.Run(r["path"])
        design = "flat" if run.num("phi") == 0 else "grooved"
        rows.setdefault(r["label"], {}).setdefault(r["pext"], {})[design] = run_row(run)
    for by_p in rows.values():
        for d in by_p.values():
            f, g = d.get("flat"), d.get("grooved")
            if f and g and f["S_c"] != g["S_c"]:
                d["slope"] = (f["mu_M"] - g["mu_M"]) / (f["S_c"] - g["S_c"])
    return rows


def print_rows(name, rows):
    print("\n%s\n" % name)
    print("| variant | P_ext | mu_M flat / grooved | S_c flat / grooved | slope | mu_max flat / grooved | "
          "min after slip flat / grooved | S_onset flat / grooved | largest BRP flat / grooved |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, by_p in rows.items():
        for pext, d in sorted(by_p.items()):
            f, g = d.get("flat"), d.get("grooved")

            def fmt(k, p=4):
                return " / ".join(("%.*f" % (p, x[k]) + ("" if x["periodic"] else "*")) if x and k in x else "-"
                                  for x in (f, g))
            print("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                label, pext, fmt("mu_M"), fmt("S_c", 3), "%.3f" % d["slope"] if "slope" in d else "-",
                fmt("mu_max"), fmt("min_after_slip", 3), fmt("S_onset", 3), fmt("S_brp_max", 3)))


def alpha_table(alpha_dir):
    out = {}
    for name in sorted(os.listdir(alpha_dir)):
        with open(os.path.join(alpha_dir, name)) as fh:
            j = json.load(fh)
        out[name[:-5].replace("_", "/")] = dict(alpha=j["alpha"], ci95=j["ci95"], residual_rms=j["residual_rms"])
    print("\n| variant | alpha (4 runs) | 95% interval | residual rms |")
    print("|---|---|---|---|")
    for label, a in out.items():
        print("| %s | %.3f | [%.3f, %.3f] | %.3f |" % (label, a["alpha"], a["ci95"][0], a["ci95"][1], a["residual_rms"]))
    return out


def table(out_json, u3_dir, *sweep_dirs):
    alpha_dir = None
    if "--alpha" in sweep_dirs:
        i = sweep_dirs.index("--alpha")
        alpha_dir, sweep_dirs = sweep_dirs[i + 1], sweep_dirs[:i] + sweep_dirs[i + 2:]
    result = {}
    for sweep_dir in sweep_dirs:
        name = os.path.basename(os.path.normpath(sweep_dir))
        if not os.path.isfile(os.path.join(sweep_dir, "index.csv")):
            continue
        result[name] = variant_rows(sweep_dir)
        print_rows(name, result[name])
    stress = {}
    if os.path.isfile(os.path.join(u3_dir, "index.csv")):
        for r in pl.index(u3_dir):
            if r["status"] in ("done", "cached"):
                stress[r["label"]] = face_stress(pl.Run(r["path"]))
    result["stress_U3"] = stress
    if alpha_dir:
        result["alpha"] = alpha_table(alpha_dir)
    if stress:
        print("\n| variant | U_3 | sigma_f/p static | sigma_f/p slipping | static share of the pressed contact | "
              "nodes without pressure (of the face's) | their area share | up to y |")
        print("|---|---|---|---|---|---|---|---|")
        for label, s in stress.items():
            print("| %s | %.4g | %s | %s | %.2f | %d of %d | %.3f | %s |" % (
                label, s["U3"], "%.3f" % s["sigma_static"] if s["sigma_static"] is not None else "-",
                "%.3f" % s["sigma_slip"] if s["sigma_slip"] is not None else "-", s["static_fraction"],
                s["open_nodes"], s["contact_nodes"], s["open_area_share"], "%.3f" % s["open_y_max"] if s["open_y_max"] is not None else "-"))
    with open(out_json, "w") as fh:
        json.dump(result, fh, indent=1)


def main(argv):
    if argv[:1] == ["run-of"] and len(argv) == 5:
        for r in pl.index(argv[1]):
            if r["label"] == argv[2] and float(r["phi"]) == float(argv[3]) and float(r["pext"]) == float(argv[4]):
                print(r["path"])
                return 0
        raise SystemExit("run-of: no case %s in %s" % (argv[2:], argv[1]))
    if argv[:1] == ["runs-of"] and len(argv) == 3:
        for r in pl.index(argv[1]):
            if r["label"] == argv[2] and r["status"] in ("done", "cached"):
                print(r["path"])
        return 0
    if argv[:1] == ["u3"] and len(argv) == 2:
        U, _ = pl.pick_snapshots(pl.Run(argv[1]))
        print(repr(float(U[2])))
        return 0
    if argv[:1] == ["table"] and len(argv) >= 4:
        table(*argv[1:])
        return 0
    raise SystemExit(__doc__)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
