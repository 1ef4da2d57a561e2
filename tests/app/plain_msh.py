#!/usr/bin/python3
"""Writes a run file's mesh (/mesh/nodes, /mesh/cells) as a gmsh MSH 2.2 ASCII file by
hand, without groove or gmsh: the physical groups are found here, from the boundary
faces of the tetrahedra (faces of one tetrahedron only) and the block's planes:
contact z = 0, top z = H, plate y = 0 with z >= H/2, symmetry x = W/2 when the mesh is
a half model (`--half`), everything else left out (free). Group numbers are
docs/meshes.md's. The nodes keep the run file's order.
Usage: plain_msh.py RUN.h5 OUT.msh [--half]"""
import sys

import h5py
import numpy as np

run, out = sys.argv[1], sys.argv[2]
half = "--half" in sys.argv[3:]
with h5py.File(run, "r") as f:
    nodes = f["mesh/nodes"][()]
    tets = f["mesh/cells"][()].astype(np.int64)

faces = np.concatenate([tets[:, [1, 2, 3]], tets[:, [0, 2, 3]], tets[:, [0, 1, 3]], tets[:, [0, 1, 2]]])
key = np.sort(faces, axis=1)
_, first, count = np.unique(key, axis=0, return_index=True, return_counts=True)
boundary = faces[first[count == 1]]

hi = nodes.max(axis=0)
tol = 1e-9 * hi.max()
xyz = nodes[boundary]  # [faces, 3 nodes, 3 coordinates]
on = lambda axis, value: np.all(np.abs(xyz[:, :, axis] - value) < tol, axis=1)
groups = {  # number: (name, faces)
    1: ("contact", on(2, 0.0)),
    2: ("top", on(2, hi[2])),
    3: ("plate", on(1, 0.0) & np.all(xyz[:, :, 2] >= hi[2] / 2 - tol, axis=1)),
}
if half:
    groups[4] = ("symmetry", on(0, hi[0]))

with open(out, "w") as f:
    f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n%d\n" % (len(groups) + 1))
    for number, (name, _) in groups.items():
        f.write('2 %d "%s"\n' % (number, name))
    f.write('3 1 "volume"\n$EndPhysicalNames\n$Nodes\n%d\n' % len(nodes))
    for i, (x, y, z) in enumerate(nodes):
        f.write("%d %.17g %.17g %.17g\n" % (i + 1, x, y, z))
    tris = [(number, t) for number, (_, mask) in groups.items() for t in boundary[mask]]
    f.write("$EndNodes\n$Elements\n%d\n" % (len(tris) + len(tets)))
    e = 0
    for number, t in tris:  # type 2: triangle; tags: physical, elementary
        e += 1
        f.write("%d 2 2 %d %d %d %d %d\n" % (e, number, number, *(t + 1)))
    for t in tets:  # type 4: tetrahedron
        e += 1
        f.write("%d 4 2 1 1 %d %d %d %d\n" % (e, *(t + 1)))
    f.write("$EndElements\n")
