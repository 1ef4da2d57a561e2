#!/usr/bin/python3
"""The XDMF beside a run file, read by a real reader (meshio's XDMF time-series reader,
Debian's python3-meshio) and compared with the HDF5 data it points at: the mesh, every
snapshot's time and every field. Then the same run with --mirror-output: the whole
block's extent, the half model's nodes first, the images x -> W - x of the nodes off the
symmetry plane (those on it shared), positive tetrahedra, and fields equal to the half
model's with the x components of the images' vectors flipped. Usage: xdmf_check.py
GROOVE WORKDIR; exit 1 on a mismatch."""
import os
import subprocess
import sys

import h5py
import meshio
import numpy as np

groove, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
os.chdir(work)
run = [groove, "simulate", "--phi", "0.5", "--depth", "0.5", "--nx", "1", "--dx", "0.25",
       "--cycles", "2", "--snapshot-every", "0.004"]
subprocess.run(run + ["--out", "run.h5"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
subprocess.run(run + ["--out", "mirrored.h5", "--mirror-output"], check=True, stdout=subprocess.DEVNULL,
               stderr=subprocess.DEVNULL)
failures = []
with h5py.File("run.h5") as f, meshio.xdmf.TimeSeriesReader("run.xdmf") as r:
    points, cells = r.read_points_cells()
    if not np.array_equal(points, f["mesh/nodes"][:]):
        failures.append("mesh nodes differ")
    tets = [c for c in cells if c.type == "tetra"]
    if len(tets) != 1 or not np.array_equal(tets[0].data, f["mesh/cells"][:]):
        failures.append("tetrahedra differ")
    steps = len(f["fields"])
    if r.num_steps != steps or steps < 2:
        failures.append(f"{r.num_steps} time steps in the XDMF, {steps} snapshots in the run file")
    for k in range(min(r.num_steps, steps)):
        t, point_data, _ = r.read_data(k)
        g = f[f"fields/{k}"]
        if t != g.attrs["t"]:
            failures.append(f"step {k}: time {t} against {g.attrs['t']}")
        for name in g:
            a, b = np.asarray(point_data[name]).reshape(g[name].shape), g[name][:]
            if not np.array_equal(a, b):
                failures.append(f"step {k}: field {name} differs by {np.abs(a - b).max()}")
        if "slip_velocity" not in point_data or not np.any(point_data["displacement"]):
            failures.append(f"step {k}: fields missing or empty")


def signed_volumes(nodes, tets):
    a, b, c, d = (nodes[tets[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)


with h5py.File("run.h5") as h, h5py.File("mirrored.h5") as m, \
        meshio.xdmf.TimeSeriesReader("mirrored.xdmf") as r2:
    half, whole = h["mesh/nodes"][:], m["mesh/nodes"][:]
    W = float(h["parameters"].attrs["W"])
    n = len(half)
    off = np.abs(half[:, 0] - W / 2) > 1e-9 * W
    image = half[off].copy()
    image[:, 0] = W - image[:, 0]
    if m["mesh"].attrs["mirrored"] != 1 or h["mesh"].attrs["mirrored"] != 0:
        failures.append("/mesh@mirrored is not 1 for the mirrored file and 0 for the other")
    if half[:, 0].max() > W / 2 + 1e-12 or not np.isclose(whole[:, 0].max(), W) or whole[:, 0].min() != 0:
        failures.append(f"x extents: half {half[:, 0].min()}..{half[:, 0].max()}, mirrored "
                        f"{whole[:, 0].min()}..{whole[:, 0].max()} (W = {W})")
    if len(whole) != n + off.sum() or not np.array_equal(whole[:n], half) or not np.array_equal(whole[n:], image):
        failures.append(f"mirrored nodes: {len(whole)} for {n} half-model nodes, {n - off.sum()} on the plane")
    cells = m["mesh/cells"][:]
    if len(cells) != 2 * len(h["mesh/cells"]) or signed_volumes(whole, cells).min() <= 0:
        failures.append("mirrored tetrahedra: not twice the half model's, or some inverted")
    points, _ = r2.read_points_cells()
    if not np.array_equal(points, whole):
        failures.append("the mirrored XDMF's points are not /mesh/nodes")
    for k in h["fields"]:
        for name in h["fields"][k]:
            a, b = h[f"fields/{k}/{name}"][:], m[f"fields/{k}/{name}"][:]
            want = a[off].copy()
            if want.shape[1] == 3:
                want[:, 0] = -want[:, 0]
            if not (np.array_equal(b[:n], a) and np.array_equal(b[n:], want)):
                failures.append(f"mirrored field {name} of snapshot {k} is not the half model's mirrored")
    if not np.any(h["fields/1/velocity"][:, 0][off]):
        failures.append("the x velocities are all 0: the mirror's sign flip is not tested")

print(f"{r.num_steps} steps, {len(points)} nodes checked, mirrored" if not failures else "\n".join(failures))
sys.exit(1 if failures else 0)
