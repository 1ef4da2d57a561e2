#pragma once
// Gmsh .msh files of a Mesh, written and read through the gmsh API, with the
// physical groups of mesh.hpp (gmsh and ParaView open them).
#include <string>

#include "groove/geometry/mesh.hpp"

namespace groove {

enum class MshVersion { v2_2, v4_1 };

/// "4.1" (or "4") and "2.2" (or "2"); anything else throws ParameterError("msh-version").
MshVersion parseMshVersion(const std::string& text);

/// Throws ParameterError("out") unless `path` ends in .msh, is not a directory and its
/// directory exists and takes a new file (a probe file is created and removed). Lets
/// the CLI fail before meshing.
void checkOutputPath(const std::string& path);

/// Writes `mesh` to `path` (ASCII). The file appears complete or not at all: gmsh
/// writes a temporary file in the same directory, which is then renamed. Failure
/// throws ParameterError("out") and leaves no file behind.
void writeMsh(const Mesh& mesh, const std::string& path, MshVersion version = MshVersion::v4_1);

/// Reads a linear-tetrahedron .msh file (any version gmsh reads) into a Mesh; faces
/// come from the 2D physical groups, oriented outward. Throws ParameterError("mesh").
Mesh readMsh(const std::string& path);

}  // namespace groove
