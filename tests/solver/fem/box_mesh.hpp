#pragma once
// TEST FIXTURE (not part of the library): a structured box mesher for the FEM-layer
// tests and the assembly benchmark, so that they build and run without gmsh and without
// the generator. Every cube is split into the 6 Kuhn (Freudenthal) tetrahedra along its
// main diagonal, which conform across cubes; optional jitter moves the nodes inside the
// box faces they lie on (faces stay planar, tets stay positive), to make the mesh
// "unstructured-ish". Boundary triangles are the faces that belong to one tet only,
// ordered outward; those on z = z1 form group "top", all others "free".
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <map>
#include <random>
#include <stdexcept>

#include "groove/geometry/mesh.hpp"

namespace groove::testing {

struct BoxSpec {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Ones();
  std::array<int, 3> cells{2, 2, 2};
  double jitter = 0.0;  ///< node displacement as a fraction of the cell size (< 0.2)
  unsigned seed = 7;
};

inline Mesh boxMesh(const BoxSpec& s) {
  const int nx = s.cells[0], ny = s.cells[1], nz = s.cells[2];
  auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  Mesh m;
  m.nodes.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  const Eigen::Vector3d h = (s.hi - s.lo).cwiseQuotient(Eigen::Vector3d(nx, ny, nz));
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int idx[3] = {i, j, k};
        for (int c = 0; c < 3; ++c) {
          double x = s.lo(c) + idx[c] * h(c);
          const double r = U(rng);  // drawn always, so the seed fixes the mesh
          if (idx[c] > 0 && idx[c] < s.cells[c]) x += s.jitter * h(c) * r;
          m.nodes(id(i, j, k), c) = x;
        }
      }
  // Kuhn split: the 6 monotone paths from corner 000 to 111.
  static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  m.tets.resize(6 * nx * ny * nz, 4);
  int t = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perm) {
          int c[3] = {i, j, k};
          m.tets(t, 0) = id(c[0], c[1], c[2]);
          for (int q = 0; q < 3; ++q) {
            ++c[p[q]];
            m.tets(t, q + 1) = id(c[0], c[1], c[2]);
          }
          ++t;
        }
  // Orient positively; refuse a tangled mesh.
  for (int e = 0; e < m.numTets(); ++e) {
    Eigen::Matrix3d J;
    for (int q = 0; q < 3; ++q) J.col(q) = (m.nodes.row(m.tets(e, q + 1)) - m.nodes.row(m.tets(e, 0))).transpose();
    double det = J.determinant();
    if (det < 0) {
      std::swap(m.tets(e, 2), m.tets(e, 3));
      det = -det;
    }
    if (!(det > 1e-12 * h.prod())) throw std::runtime_error("boxMesh: jitter tangled the mesh");
  }
  // Boundary faces: the faces of one tet only. Face opposite local node q, ordered so
  // that its right-hand normal points away from node q.
  static const int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> seen;
  for (int e = 0; e < m.numTets(); ++e)
    for (const auto& f : face) {
      std::array<int, 3> tri{m.tets(e, f[0]), m.tets(e, f[1]), m.tets(e, f[2])};
      auto key = tri;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = seen.try_emplace(key, 1, tri);
      if (!inserted) ++it->second.first;
    }
  std::vector<std::array<int, 3>> top, other;
  for (const auto& [key, v] : seen) {
    if (v.first != 1) continue;
    bool onTop = true;
    for (int n : v.second) onTop = onTop && m.nodes(n, 2) == s.hi(2);
    (onTop ? top : other).push_back(v.second);
  }
  auto toArray = [](const std::vector<std::array<int, 3>>& v) {
    TriArray a(v.size(), 3);
    for (size_t r = 0; r < v.size(); ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = v[r][c];
    return a;
  };
  m.faces[group::top] = toArray(top);
  m.faces[group::free] = toArray(other);
  return m;
}

}  // namespace groove::testing
