#!/usr/bin/python3
"""Runs an example and the same computation through the `groove` command line, and
compares: the library and the CLI must give the same numbers for the same inputs.

    check.py EXAMPLE_NAME EXAMPLE_BINARY GROOVE_BINARY WORK_DIR
"""
import json
import os
import re
import shutil
import subprocess
import sys

# Same code, same inputs: the results agree to round-off (they are the same digits on
# any thread count); a different set-up (mesh, bounds, analysis) moves them by far more.
REL_TOL = 1e-9


def run(cmd, cwd, echo=True):
    """Runs cmd in cwd and returns its stdout (shown when echo, or when it fails)."""
    print("$", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if echo or p.returncode != 0:
        sys.stdout.write(p.stdout)
        sys.stderr.write(p.stderr)
    if p.returncode != 0:
        sys.exit(f"exit status {p.returncode}")
    return p.stdout


def value(text, pattern):
    m = re.search(pattern, text, re.MULTILINE)
    if not m:
        sys.exit(f"no match for {pattern!r} in the example's output")
    return m.groups() if len(m.groups()) > 1 else m.group(1)


def same(name, ours, cli):
    ours, cli = float(ours), float(cli)
    ok = abs(ours - cli) <= REL_TOL * max(abs(cli), 1.0)
    print(f"{name}: example {ours!r}, CLI {cli!r}: {'same' if ok else 'DIFFERENT'}")
    return ok


def flat_block(example, groove, work):
    out = run([example], work)
    cli = json.loads(run([groove, "simulate", "--phi", "0", "--depth", "0", "--dx", "0.25",
                          "--cycles", "6", "--json"], work, echo=False))
    return same("mu_M", value(out, r"^mu_M (\S+)$"), cli["mu_M"]) and \
        same("S_c", value(out, r"^S_c (\S+)$"), cli["S_c"])


def design(example, groove, work):
    out = run([example], work)
    fem = re.findall(r"^FEM phi (\S+) depth (\S+): mu_M (\S+) S_c (\S+)", out, re.MULTILINE)
    if len(fem) != 2:
        sys.exit("expected two FEM lines in the example's output")
    # The paper's result, which the coarse mesh keeps: wider grooves, lower mu_M.
    falls = float(fem[1][2]) < float(fem[0][2])
    print(f"mu_M falls from phi {fem[0][0]} to {fem[1][0]}: {'yes' if falls else 'NO'}")
    # One of the example's runs against `groove simulate` with the same inputs.
    phi, depth, mu_M, S_c = fem[1]
    cli = json.loads(run([groove, "simulate", "--nx", "1", "--phi", phi, "--depth", depth, "--dx", "0.25",
                          "--cycles", "6", "--json"], work, echo=False))
    ok = [falls, same("mu_M", mu_M, cli["mu_M"]), same("S_c", S_c, cli["S_c"])]
    # The calibration and the design from the example's FEM values (all 17 digits).
    with open(os.path.join(work, "fem.csv"), "w") as f:
        f.write("pext,phi,depth,L,mu_M,S_c\n")
        for phi, depth, mu_M, S_c in fem:
            f.write(f"0.003,{phi},{depth},4,{mu_M},{S_c}\n")
    cal = json.loads(run([groove, "calibrate", "--table", "fem.csv", "--json"], work, echo=False))
    target = value(out, r"^target (\S+)$")
    opt = json.loads(run([groove, "optimize", "--target-mu", target, "--pext", "0.003",
                          "--alpha", repr(cal["alpha"]), "--min-pillar", "0.5", "--json"], work, echo=False))
    nx, phi, depth = value(out, r"^design nx (\S+) phi (\S+) depth (\S+)")
    d = opt["design"]
    ok += [same("alpha", value(out, r"^alpha (\S+)$"), cal["alpha"]),
           same("nx", nx, d["nx"]), same("phi", phi, d["phi"]), same("depth", depth, d["depth"])]
    return all(ok)


def user_mesh(example, groove, work):
    # The user's step: gmsh meshes the .geo (Debian's gmsh, installed with the build's
    # dependencies); the example and the CLI run the same file.
    here = os.path.dirname(os.path.abspath(__file__))
    run(["gmsh", "-3", os.path.join(here, "ex3_block.geo"), "-o", "block.msh"], work, echo=False)
    out = run([example, "block.msh"], work)
    cli = json.loads(run([groove, "simulate", "--mesh", "block.msh", "--cycles", "2", "--json"], work,
                         echo=False))
    return same("mu_M", value(out, r"^mu_M (\S+)$"), cli["mu_M"]) and \
        same("S_c", value(out, r"^S_c (\S+)$"), cli["S_c"])


def main():
    name, example, groove, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    check = {"ex1_flat_block": flat_block, "ex2_design": design, "ex3_user_mesh": user_mesh}[name]
    sys.exit(0 if check(example, groove, work) else 1)


if __name__ == "__main__":
    main()
