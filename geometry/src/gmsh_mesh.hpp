#pragma once
// Moving a Mesh in and out of the current gmsh model (inside a GmshSession).
#include "groove/geometry/mesh.hpp"

namespace groove::detail {

/// The current gmsh model as a Mesh: the nodes of its tetrahedra renumbered 0-based
/// in gmsh's order, tets positively oriented, the triangles of every named 2D physical
/// group oriented outward. Every group name of mesh.hpp is a key (empty if absent).
/// Throws ParameterError("mesh") if the model holds 3D elements other than linear tets.
Mesh extractMesh();

/// Adds `mesh` to the current gmsh model as discrete entities: one volume, one
/// surface per non-empty face group, each in a physical group of the same name.
void loadMesh(const Mesh& mesh);

}  // namespace groove::detail
