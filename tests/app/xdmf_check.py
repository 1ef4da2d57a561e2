#!/usr/bin/python3
"""The XDMF beside a run file, read by a real reader (meshio's XDMF time-series reader,
Debian's python3-meshio) and compared with the HDF5 data it points at: the mesh, every
snapshot's time and every field. Usage: xdmf_check.py GROOVE WORKDIR; exit 1 on a
mismatch."""
import os
import subprocess
import sys

import h5py
import meshio
import numpy as np

groove, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
os.chdir(work)
subprocess.run([groove, "simulate", "--phi", "0.5", "--depth", "0.5", "--nx", "1", "--dx", "0.25",
                "--cycles", "2", "--snapshot-every", "0.004", "--out", "run.h5"],
               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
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
print(f"{r.num_steps} steps, {len(points)} nodes checked" if not failures else "\n".join(failures))
sys.exit(1 if failures else 0)
