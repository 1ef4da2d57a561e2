#!/usr/bin/env bash
# The numerical-stability stress matrix: the paper's flat and grooved block at a
# coarse mesh (H/4, so the whole matrix takes minutes), with one parameter at a
# time pushed to the edge of the ranges users may give:
#   P_ext 1e-4 .. 0.05, mu_S - mu_K 0.01 .. 0.6, v_c over three decades,
#   v_e / V 1e-3 .. 0.5, eta1 0.1 .. 10, nu 0.49, phi 0.9, pillars two cells wide,
#   d = 0.9 H, the integrator tolerance loosened and tightened 100x, 50 cycles.
# Each case reports: finite state, the energy balance residual, mu_M, or the
# diagnosis of a failure (the run file is written either way). Then the table.
#   studies/stress/run.sh            (OUT=out/stress, GROOVE=build/app/groove)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
GROOVE="${GROOVE:-$ROOT/build/app/groove}"
OUT="${OUT:-out/stress}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
mkdir -p "$OUT"
cat > "$OUT/stress.toml" <<'TOML'
[sweep]
mode = "list"
[base]
dx = 0.25
nx = 1
phi = 0.5
depth = 0.5
cycles = 4
u-max = 0.12
# the reference
[[case]]
label = "reference"
[[case]]
phi = 0.0
label = "flat"
# pressure
[[case]]
pext = 1e-4
label = "P_ext = 1e-4"
[[case]]
pext = 0.05
label = "P_ext = 0.05"
# weakening mu_S - mu_K
[[case]]
mu-s = 0.11
label = "mu_S - mu_K = 0.01"
[[case]]
mu-s = 0.7
label = "mu_S - mu_K = 0.6"
# v_c over three decades around the paper's 4.81e-4
[[case]]
vc = 4.81e-5
label = "v_c = 4.81e-5"
[[case]]
vc = 4.81e-3
label = "v_c = 4.81e-3"
[[case]]
vc = 4.81e-2
label = "v_c = 4.81e-2"
# v_e / V
[[case]]
ve = 2.83e-8
label = "v_e / V = 1e-3"
[[case]]
ve = 1.415e-5
label = "v_e / V = 0.5"
# viscosity
[[case]]
eta1 = 0.1
eta2 = 0.1
label = "eta1 = eta2 = 0.1"
[[case]]
eta1 = 10.0
eta2 = 10.0
label = "eta1 = eta2 = 10"
# nearly incompressible
[[case]]
nu = 0.49
label = "nu = 0.49"
# extreme grooves
[[case]]
phi = 0.9
dx = 0.05
grading = 1.3
dx-max = 0.25
label = "phi = 0.9 (pillar 0.1 = 2 cells)"
[[case]]
depth = 0.9
label = "d = 0.9 H"
# integrator tolerance 100x looser and tighter
[[case]]
tol = 0.1
label = "tol = 1e-1"
[[case]]
tol = 1e-5
label = "tol = 1e-5"
# a long run
[[case]]
phi = 0.0
cycles = 50
no-periodic-stop = true
u-max = 1.0
label = "flat, 50 cycles"
TOML
t0=$SECONDS
"$GROOVE" sweep --config "$OUT/stress.toml" --out "$OUT" > /dev/null || true
echo "stress matrix: $((SECONDS - t0)) s" >&2
/usr/bin/python3 "$(dirname "$0")/table.py" "$OUT" | tee "$OUT/stress_table.md"
