#pragma once
// Independent checks of a Mesh for the geometry tests: computed from the tets and
// coordinates alone, without the generator's own helpers.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <vector>

#include <Eigen/Geometry>

#include "groove/geometry/mesh.hpp"

namespace groove::test {

using V3 = Eigen::Vector3d;
using Tri = std::array<int, 3>;

inline V3 node(const Mesh& m, int i) { return m.nodes.row(i).transpose(); }

/// Signed volume of tet e, det[x1-x0, x2-x0, x3-x0] / 6.
inline double tetVolume(const Mesh& m, int e) {
  const V3 a = node(m, m.tets(e, 0));
  return (node(m, m.tets(e, 1)) - a).dot((node(m, m.tets(e, 2)) - a).cross(node(m, m.tets(e, 3)) - a)) / 6.0;
}

inline double meshVolume(const Mesh& m) {
  double v = 0.0;
  for (int e = 0; e < m.numTets(); ++e) v += tetVolume(m, e);
  return v;
}

/// Right-hand normal (length = 2 area) of a triangle.
inline V3 normal(const Mesh& m, const Tri& t) {
  return (node(m, t[1]) - node(m, t[0])).cross(node(m, t[2]) - node(m, t[0]));
}
inline V3 centroid(const Mesh& m, const Tri& t) {
  return (node(m, t[0]) + node(m, t[1]) + node(m, t[2])) / 3.0;
}
inline Tri sorted(Tri t) {
  std::sort(t.begin(), t.end());
  return t;
}
inline Tri row(const TriArray& a, int r) { return {a(r, 0), a(r, 1), a(r, 2)}; }

inline double area(const Mesh& m, const TriArray& tris) {
  double s = 0.0;
  for (int r = 0; r < tris.rows(); ++r) s += 0.5 * normal(m, row(tris, r)).norm();
  return s;
}

/// Boundary of the tet mesh: faces used by exactly one tet, keyed by sorted nodes and
/// ordered so that the opposite vertex lies behind them (outward), decided by geometry.
inline std::map<Tri, Tri> boundaryFaces(const Mesh& m) {
  std::map<Tri, std::pair<int, Tri>> count;
  for (int e = 0; e < m.numTets(); ++e) {
    for (int skip = 0; skip < 4; ++skip) {
      Tri t;
      int k = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) t[k++] = m.tets(e, i);
      const V3 opposite = node(m, m.tets(e, skip));
      if ((opposite - node(m, t[0])).dot(normal(m, t)) > 0.0) std::swap(t[1], t[2]);
      auto& c = count[sorted(t)];
      ++c.first;
      c.second = t;
    }
  }
  std::map<Tri, Tri> boundary;
  for (const auto& [key, c] : count)
    if (c.first == 1) boundary[key] = c.second;
  return boundary;
}

/// Connected components of a set of triangles, joined through shared edges.
inline int components(const TriArray& tris) {
  std::vector<int> parent(tris.rows());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::map<std::pair<int, int>, int> edge_owner;
  for (int r = 0; r < tris.rows(); ++r)
    for (int k = 0; k < 3; ++k) {
      const int a = tris(r, k), b = tris(r, (k + 1) % 3);
      const auto [it, fresh] = edge_owner.emplace(std::minmax(a, b), r);
      if (!fresh) parent[find(r)] = find(it->second);
    }
  int n = 0;
  for (int r = 0; r < tris.rows(); ++r) n += find(r) == r;
  return n;
}

/// Distinct values of one coordinate, rounded to `tol`.
inline std::vector<double> levels(const Mesh& m, int axis, double tol = 1e-9) {
  std::vector<double> v;
  for (int i = 0; i < m.numNodes(); ++i) v.push_back(m.nodes(i, axis));
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  return out;
}

inline bool hasLevel(const Mesh& m, int axis, double value, double tol = 1e-12) {
  for (int i = 0; i < m.numNodes(); ++i)
    if (std::abs(m.nodes(i, axis) - value) < tol) return true;
  return false;
}

}  // namespace groove::test
