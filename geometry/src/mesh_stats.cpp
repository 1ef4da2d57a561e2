#include "groove/geometry/mesh_stats.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace groove {

namespace {
using V3 = Eigen::Vector3d;
V3 vec(const double* p) { return V3(p[0], p[1], p[2]); }
}  // namespace

double radiusRatio(const double* pa, const double* pb, const double* pc, const double* pd) {
  const V3 a = vec(pa), b = vec(pb), c = vec(pc), d = vec(pd);
  const double volume = std::abs((b - a).dot((c - a).cross(d - a))) / 6.0;
  const double area = 0.5 * ((b - a).cross(c - a).norm() + (b - a).cross(d - a).norm() +
                             (c - a).cross(d - a).norm() + (c - b).cross(d - b).norm());
  // r_in = 3 V / A; r_circ from the products of opposite edge lengths
  // (R = sqrt((p+q+r)(p+q-r)(p-q+r)(-p+q+r)) / (24 V)).
  const double p = (b - a).norm() * (d - c).norm();
  const double q = (c - a).norm() * (d - b).norm();
  const double r = (d - a).norm() * (c - b).norm();
  const double k = (p + q + r) * (p + q - r) * (p - q + r) * (-p + q + r);
  if (volume <= 0.0 || k <= 0.0) return 0.0;
  const double r_in = 3.0 * volume / area;
  const double r_circ = std::sqrt(k) / (24.0 * volume);
  return 3.0 * r_in / r_circ;
}

MeshStats meshStats(const Mesh& mesh) {
  MeshStats s;
  s.nodes = mesh.numNodes();
  s.tets = mesh.numTets();
  s.half = mesh.half;
  for (const auto& [name, tris] : mesh.faces) s.faces[name] = static_cast<int>(tris.rows());

  double volume = 0.0, quality = 1.0;
  double h_min = std::numeric_limits<double>::infinity(), h_max = 0.0;
  const long n = s.tets;
  const auto& X = mesh.nodes;
#pragma omp parallel for schedule(static) reduction(+ : volume) reduction(min : quality, h_min) \
    reduction(max : h_max)
  for (long e = 0; e < n; ++e) {
    const double* p[4];
    for (int k = 0; k < 4; ++k) p[k] = X.row(mesh.tets(e, k)).data();
    const V3 a = vec(p[0]);
    volume += (vec(p[1]) - a).dot((vec(p[2]) - a).cross(vec(p[3]) - a)) / 6.0;
    quality = std::min(quality, radiusRatio(p[0], p[1], p[2], p[3]));
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double len = (vec(p[j]) - vec(p[i])).norm();
        h_min = std::min(h_min, len);
        h_max = std::max(h_max, len);
      }
  }
  s.volume = volume;
  s.min_quality = n > 0 ? quality : 0.0;
  s.h_min = n > 0 ? h_min : 0.0;
  s.h_max = h_max;

  s.contact_area = groupArea(mesh, group::contact);
  return s;
}

double groupArea(const Mesh& mesh, const char* group) {
  const auto it = mesh.faces.find(group);
  if (it == mesh.faces.end()) return 0.0;
  const TriArray& t = it->second;
  const auto& X = mesh.nodes;
  double area = 0.0;
  for (int r = 0; r < t.rows(); ++r) {
    const V3 a = vec(X.row(t(r, 0)).data());
    area += 0.5 * (vec(X.row(t(r, 1)).data()) - a).cross(vec(X.row(t(r, 2)).data()) - a).norm();
  }
  return area;
}

}  // namespace groove
