#pragma once
// A block mesh from a file (`simulate --mesh`): what makes a tetrahedral mesh a
// groove block, and the design it fixes. The block lies in x, y, z >= 0 with a
// corner at the origin, the rigid substrate at z = 0 and the plate on y = 0; its
// physical groups are those of mesh.hpp: `volume` (the tetrahedra), `contact`
// (on z = 0), `top` (on z = H), `plate` (on y = 0), and `symmetry` (on x = W/2)
// for a half model. Every other boundary face is free, named or not.
#include <string>

#include "groove/core/design.hpp"
#include "groove/geometry/mesh.hpp"

namespace groove {

/// Throws ParameterError("mesh"), its message naming the file and the group, unless
/// `mesh` is a block mesh: contact, top and plate present, each on its plane (within
/// 1e-6 of the block's largest extent: the round-off of a CAD kernel, far below any
/// cell), symmetry (when present) on the block's largest x, the corner at the origin.
void checkBlockMesh(const Mesh& mesh, const std::string& path);

/// The design a block mesh fixes, for the whole block: L, H and W from its bounding box
/// (W twice its width for a half mesh); phi = 1 - contact area / (L W); n_x from the
/// separate x-intervals of the contact face (a half mesh's pillar on x = W/2 counts
/// once); depth from the lowest downward-facing boundary face above z = 0 (the groove
/// floor). A flat mesh gives phi = 0, n_x = 1, depth = 0.
GrooveDesign measureDesign(const Mesh& mesh);

/// readMsh(path), then checkBlockMesh: the block mesh of a file, or ParameterError("mesh").
Mesh readBlockMesh(const std::string& path);

}  // namespace groove
