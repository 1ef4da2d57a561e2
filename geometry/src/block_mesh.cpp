#include "groove/geometry/block_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "groove/core/parameter.hpp"
#include "groove/geometry/mesh_stats.hpp"
#include "groove/geometry/msh_io.hpp"

namespace groove {

namespace {

using V3 = Eigen::Vector3d;

struct Box {
  V3 lo, hi;
  double tol() const { return 1e-6 * (hi - lo).maxCoeff(); }
};

Box boundingBox(const Mesh& mesh) {
  return {mesh.nodes.colwise().minCoeff().transpose(), mesh.nodes.colwise().maxCoeff().transpose()};
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

const TriArray* groupFaces(const Mesh& mesh, const char* name) {
  const auto it = mesh.faces.find(name);
  return it == mesh.faces.end() || it->second.rows() == 0 ? nullptr : &it->second;
}

// Every node of the group on the plane x_axis = value, or ParameterError naming it.
void requireOnPlane(const Mesh& mesh, const std::string& path, const char* name, int axis, double value,
                    const std::string& plane, double tol) {
  const TriArray* f = groupFaces(mesh, name);
  if (!f) return;
  for (int r = 0; r < f->rows(); ++r)
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.nodes((*f)(r, k), axis);
      if (std::abs(x - value) > tol)
        throw ParameterError("mesh", "parameter 'mesh' = '" + path + "': physical group '" + name +
                                         "' must lie on " + plane + ", but has a node at " + "xyz"[axis] +
                                         " = " + num(x));
    }
}

// The number of separate x-intervals the contact triangles cover.
int contactIntervals(const Mesh& mesh, double tol, bool* touches_hi, double x_hi) {
  const TriArray& f = mesh.faces.at(group::contact);
  std::vector<std::pair<double, double>> iv(f.rows());
  for (int r = 0; r < f.rows(); ++r) {
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (int k = 0; k < 3; ++k) {
      lo = std::min(lo, mesh.nodes(f(r, k), 0));
      hi = std::max(hi, mesh.nodes(f(r, k), 0));
    }
    iv[r] = {lo, hi};
  }
  std::sort(iv.begin(), iv.end());
  int n = 0;
  double end = -std::numeric_limits<double>::max();
  for (const auto& [lo, hi] : iv) {
    if (lo > end + tol) ++n;
    end = std::max(end, hi);
  }
  *touches_hi = end >= x_hi - tol;
  return n;
}

// The lowest boundary face above z = 0 whose outward normal points down (a groove
// floor); 0 when there is none. Boundary faces: tet faces that appear once.
double grooveFloor(const Mesh& mesh, double tol) {
  struct Face {
    std::array<int, 3> key;
    int tet, opposite;
  };
  std::vector<Face> faces;
  faces.reserve(4 * mesh.tets.rows());
  for (int e = 0; e < mesh.tets.rows(); ++e)
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> t{mesh.tets(e, (k + 1) % 4), mesh.tets(e, (k + 2) % 4), mesh.tets(e, (k + 3) % 4)};
      std::sort(t.begin(), t.end());
      faces.push_back({t, e, mesh.tets(e, k)});
    }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.key < b.key; });
  double floor = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const bool repeated = (i > 0 && faces[i - 1].key == faces[i].key) ||
                          (i + 1 < faces.size() && faces[i + 1].key == faces[i].key);
    if (repeated) continue;
    const auto& k = faces[i].key;
    const V3 a = mesh.nodes.row(k[0]), b = mesh.nodes.row(k[1]), c = mesh.nodes.row(k[2]);
    V3 n = (b - a).cross(c - a).normalized();
    if (n.dot(a - V3(mesh.nodes.row(faces[i].opposite))) < 0) n = -n;  // outward
    const double z = std::min({a.z(), b.z(), c.z()});
    if (n.z() < -0.999 && z > tol) floor = std::min(floor, z);
  }
  return std::isfinite(floor) ? floor : 0.0;
}

}  // namespace

void checkBlockMesh(const Mesh& mesh, const std::string& path) {
  const std::string where = "parameter 'mesh' = '" + path + "': ";
  const struct {
    const char* name;
    const char* what;
  } required[] = {{group::contact, "the contact face on z = 0"},
                  {group::top, "the loaded top face on z = H"},
                  {group::plate, "the pushed face on y = 0"}};
  for (const auto& g : required)
    if (!groupFaces(mesh, g.name))
      throw ParameterError("mesh", where + "no 2D physical group '" + g.name + "' (number " +
                                       std::to_string(group::numberOf(g.name)) + ": " + g.what + ")");
  const Box box = boundingBox(mesh);
  const double tol = box.tol();
  for (int k = 0; k < 3; ++k)
    if (std::abs(box.lo[k]) > tol)
      throw ParameterError("mesh", where + "the block must have its corner at the origin (x, y, z >= 0), "
                                           "but its smallest " + "xyz"[k] + " is " + num(box.lo[k]));
  requireOnPlane(mesh, path, group::contact, 2, 0.0, "z = 0 (the substrate)", tol);
  requireOnPlane(mesh, path, group::top, 2, box.hi.z(), "z = H = " + num(box.hi.z()) + " (the block's top)", tol);
  requireOnPlane(mesh, path, group::plate, 1, 0.0, "y = 0", tol);
  requireOnPlane(mesh, path, group::symmetry, 0, box.hi.x(), "the block's largest x (x = W/2)", tol);
}

GrooveDesign measureDesign(const Mesh& mesh) {
  const Box box = boundingBox(mesh);
  const double tol = box.tol();
  const bool half = groupFaces(mesh, group::symmetry) != nullptr;
  GrooveDesign g;
  g.L = box.hi.y();
  g.H = box.hi.z();
  g.W = half ? 2 * box.hi.x() : box.hi.x();
  const double a = (half ? 2 : 1) * groupArea(mesh, group::contact);
  g.phi = std::max(0.0, 1.0 - a / (g.L * g.W));
  if (g.phi < 1e-9) g.phi = 0;  // a flat block's contact area, up to round-off
  bool centre = false;
  const int k = contactIntervals(mesh, tol, &centre, box.hi.x());
  g.nx = half ? 2 * k - (centre ? 1 : 0) : k;
  g.depth = grooveFloor(mesh, tol);
  if (g.phi == 0) {
    g.nx = 1;
    g.depth = 0;
  }
  return g;
}

Mesh readBlockMesh(const std::string& path) {
  Mesh mesh = readMsh(path);
  checkBlockMesh(mesh, path);
  return mesh;
}

}  // namespace groove
