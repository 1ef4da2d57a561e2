#pragma once
// The parametric gmsh generator for the grooved block (DESIGN.md sections 1 and 3).
//
// The mesh is structured: a cross-section in the x-z plane, cut at every pillar wall,
// at z = d and at z = H/2 (the plate edge), is triangulated by extruding lines and
// then extruded along y; gmsh splits each prism into 3 tetrahedra, so every cube of
// side dx holds 6 tetrahedra (dx = H/48 is the paper's mesh). Cell counts per segment
// come from dx; at fixed counts the node positions are continuous in the design
// parameters, so an optimizer sees a smooth response.
//
// Grading: cells are dx at the contact face z = 0 and at the plate edge (z = H/2,
// y = 0) and grow geometrically, by `grading` per cell, away from them, optionally up
// to dx_max; x is always uniform. The full mesh is the half mesh (x in [0, W/2])
// mirrored about x = W/2, node for node.
#include "groove/core/design.hpp"
#include "groove/geometry/mesh.hpp"

namespace groove {

struct MeshOptions {
  double dx = 1.0 / 48.0;  ///< cell size (the finest when graded), 0 < dx <= H/2; paper: H/48
  double grading = 1.0;    ///< cell growth ratio away from contact and plate edge; 1..1.5
  double dx_max = 0.0;     ///< cap on graded cell sizes, dx <= dx_max; 0: no cap
  bool uniform_y = false;  ///< graded: keep y cells dx (grade z only; the whole face at dx)
  bool half = false;       ///< mesh x in [0, W/2] with a "symmetry" face at x = W/2
  bool verbose = false;    ///< let gmsh print its log
  long long max_tets = 30'000'000;  ///< refuse larger meshes (about 10 GiB while meshing)
};

/// Throws ParameterError unless the design can be meshed at these options: the design
/// is valid; with grooves (phi > 0) 0 < depth < H and the pillar width W/n_x - l_g is
/// at least 2 dx; 0 < dx <= H/2; 1 <= grading <= 1.5; dx_max is 0 or >= dx; the mesh
/// stays under max_tets. Names "depth", "groove-width", "dx", "grading", "dx-max", ...
void validate(const GrooveDesign& design, const MeshOptions& options);

/// Validates, meshes with gmsh and returns the tetrahedral mesh with its physical
/// groups (mesh.hpp): nodes 0-based, tets positively oriented, faces outward. `faces`
/// has every group name, empty where absent ("groove" of a flat block); "symmetry"
/// only for a half mesh. Serialised with every other gmsh use (one at a time).
Mesh generateMesh(const GrooveDesign& design, const MeshOptions& options);

}  // namespace groove
