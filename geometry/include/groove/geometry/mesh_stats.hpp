#pragma once
// Mesh statistics for `groove mesh --json` and for sanity checks in studies.
#include <map>
#include <string>

#include "groove/geometry/mesh.hpp"

namespace groove {

struct MeshStats {
  int nodes = 0;
  int tets = 0;
  double volume = 0.0;        ///< sum of tetrahedron volumes (of the half, for a half mesh)
  double contact_area = 0.0;  ///< area of the "contact" faces
  double min_quality = 0.0;   ///< worst normalized radius ratio 3 r_in / r_circ (1: regular)
  double h_min = 0.0;         ///< shortest edge
  double h_max = 0.0;         ///< longest edge
  std::map<std::string, int> faces;  ///< triangles per physical group
  bool half = false;
};

/// Statistics of `mesh` in one pass over its tetrahedra (OpenMP).
MeshStats meshStats(const Mesh& mesh);

/// The area of a physical group's triangles (0 when the mesh has no such group).
double groupArea(const Mesh& mesh, const char* group);

/// Normalized radius ratio 3 r_in / r_circ of one tetrahedron: 1 for the regular one,
/// 0 for a flat one. gmsh's split of a cube into 6 gives three shapes: 0.732, 0.717
/// and 0.623 (the worst of a uniform mesh).
double radiusRatio(const double* a, const double* b, const double* c, const double* d);

}  // namespace groove
