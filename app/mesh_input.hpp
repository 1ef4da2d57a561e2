#pragma once
// simulate --mesh FILE.msh: the user's block mesh, read and checked
// (geometry/block_mesh.hpp). The mesh is the geometry: the design it fixes replaces
// the design flags, and a design flag given that contradicts it is refused.
#include <memory>
#include <string>

#include "common.hpp"
#include "groove/geometry/mesh.hpp"

namespace groove::app {

struct MeshInput {
  std::shared_ptr<const Mesh> mesh;
  std::string hash;  ///< the file's bytes (fileHash): /parameters@mesh_hash, part of the run cache key
};

/// Reads and checks the block mesh at `path` (ParameterError("mesh") naming the group).
/// Every design flag given (L, W, H, nx, phi, groove-width, depth) must agree with the
/// mesh within 1e-6 of its largest extent (n_x exactly), else ParameterError naming the
/// flag and the mesh's value; n_x and depth of a flat mesh fix nothing and are kept as
/// given (1 and 0 when not). `design` then holds the mesh's design. The flags that
/// shape a generated mesh (dx, grading, dx-max, uniform-y) are refused, and so is
/// --full with a half mesh (one with a `symmetry` group).
MeshInput readMeshInput(const std::string& path, const ParamRegistry& reg, DesignInput& design);

}  // namespace groove::app
