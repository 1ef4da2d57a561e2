#pragma once
// Mesh: what the generator hands to the solver, without a file round trip.
// Linear tetrahedra, positively oriented (det[x1-x0, x2-x0, x3-x0] > 0).
// Boundary faces are grouped by physical name; each triangle is ordered so that
// its right-hand normal points out of the body.
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace groove {

/// Physical group names shared by the generator, the .msh file and the solver.
namespace group {
inline constexpr const char* volume = "volume";
inline constexpr const char* contact = "contact";    ///< pillar bottoms, z = 0
inline constexpr const char* groove = "groove";      ///< groove floors and pillar walls
inline constexpr const char* top = "top";            ///< z = H, pressure P_ext
inline constexpr const char* plate = "plate";        ///< y = 0, H/2 <= z <= H
inline constexpr const char* symmetry = "symmetry";  ///< x = W/2 of the half model
inline constexpr const char* free = "free";          ///< every other boundary face

/// A group's gmsh physical number: fixed, whatever the mesh (full or half, flat or
/// grooved), so that a .geo script or a post-processor may rely on it.
struct Number {
  const char* name;
  int dim;  ///< 3: the tetrahedra; 2: boundary triangles
  int tag;
};
inline constexpr Number numbers[] = {{volume, 3, 1},   {contact, 2, 1}, {top, 2, 2},
                                     {plate, 2, 3},    {symmetry, 2, 4}, {groove, 2, 5},
                                     {free, 2, 6}};
/// The fixed number of a group (0 for a name groove does not know).
int numberOf(const std::string& name);
/// The name of the group numbered `tag` in dimension `dim` ("" if none).
std::string nameOf(int dim, int tag);
}  // namespace group

using NodeArray = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using TetArray = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;
using TriArray = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Mesh {
  NodeArray nodes;                     ///< node coordinates (x, y, z)
  TetArray tets;                       ///< 0-based node indices
  std::map<std::string, TriArray> faces;  ///< boundary triangles per physical group
  bool half = false;                   ///< x in [0, W/2] with a symmetry face

  int numNodes() const { return static_cast<int>(nodes.rows()); }
  int numTets() const { return static_cast<int>(tets.rows()); }
};

}  // namespace groove
