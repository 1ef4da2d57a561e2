#pragma once
// Linear-time operations on a Mesh: orienting tetrahedra and boundary faces, and
// building the full mesh from the half one.
#include "groove/geometry/mesh.hpp"

namespace groove::detail {

/// Swaps two nodes of every tetrahedron with det[x1-x0, x2-x0, x3-x0] < 0.
void orientTets(const NodeArray& nodes, TetArray& tets);

/// Reorders every face triangle so that its right-hand normal points out of the
/// (positively oriented) tetrahedron it bounds. Hash lookup of the 4 faces of every
/// tetrahedron, O(tets). Throws std::runtime_error if a triangle is not the face of
/// exactly one tetrahedron, i.e. it is not on the boundary.
void orientFacesOutward(const TetArray& tets, std::map<std::string, TriArray>& faces);

/// The full block from a half mesh (x in [0, W/2]): every node off the symmetry face
/// gets a mirror image at W - x, appended after the half's nodes; tets and faces are
/// mirrored with their orientation kept; the "symmetry" group (now interior) is dropped.
Mesh mirrorHalf(const Mesh& half, double W);

}  // namespace groove::detail
