#include "mesh_ops.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace groove::detail {

namespace {

// A triangle by its sorted nodes, hashed for O(1) lookup.
struct FaceKey {
  int a, b, c;
  bool operator==(const FaceKey&) const = default;
};
FaceKey faceKey(int i, int j, int k) {
  if (i > j) std::swap(i, j);
  if (j > k) std::swap(j, k);
  if (i > j) std::swap(i, j);
  return {i, j, k};
}
struct FaceHash {
  std::size_t operator()(const FaceKey& f) const {
    std::uint64_t h = static_cast<std::uint32_t>(f.a);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(f.b);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(f.c);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

// The faces of a positively oriented tet (v0..v3), each ordered with its normal out.
constexpr int kOutwardFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

}  // namespace

void orientTets(const NodeArray& nodes, TetArray& tets) {
  const long n = tets.rows();
#pragma omp parallel for schedule(static)
  for (long e = 0; e < n; ++e) {
    const Eigen::RowVector3d x0 = nodes.row(tets(e, 0));
    const Eigen::RowVector3d a = nodes.row(tets(e, 1)) - x0;
    const Eigen::RowVector3d b = nodes.row(tets(e, 2)) - x0;
    const Eigen::RowVector3d c = nodes.row(tets(e, 3)) - x0;
    if (a.dot(b.cross(c)) < 0.0) std::swap(tets(e, 2), tets(e, 3));
  }
}

void orientFacesOutward(const TetArray& tets, std::map<std::string, TriArray>& faces) {
  // Index every face triangle (there are far fewer than tet faces), then look up
  // the faces of every tet in it.
  std::vector<TriArray*> owner;
  std::vector<int> row;
  std::unordered_map<FaceKey, int, FaceHash> index;
  for (auto& [name, tris] : faces) {
    for (int r = 0; r < tris.rows(); ++r) {
      index.emplace(faceKey(tris(r, 0), tris(r, 1), tris(r, 2)), static_cast<int>(row.size()));
      owner.push_back(&tris);
      row.push_back(r);
    }
  }
  if (index.size() != row.size())
    throw std::runtime_error("mesh: a boundary triangle appears twice in the face groups");

  std::vector<int> hits(row.size(), 0);
  const long n = tets.rows();
#pragma omp parallel for schedule(static)
  for (long e = 0; e < n; ++e) {
    for (const auto& f : kOutwardFaces) {
      const int i = tets(e, f[0]), j = tets(e, f[1]), k = tets(e, f[2]);
      const auto it = index.find(faceKey(i, j, k));
      if (it == index.end()) continue;
      const int t = it->second;
#pragma omp atomic
      ++hits[t];
      (*owner[t])(row[t], 0) = i;  // distinct rows: no two threads write the same
      (*owner[t])(row[t], 1) = j;
      (*owner[t])(row[t], 2) = k;
    }
  }
  for (std::size_t t = 0; t < hits.size(); ++t)
    if (hits[t] != 1)
      throw std::runtime_error("mesh: a group triangle bounds " + std::to_string(hits[t]) +
                               " tetrahedra instead of 1");
}

Mesh mirrorHalf(const Mesh& half, double W) {
  const int n = half.numNodes();
  // Nodes on the symmetry face stay; all others get an image.
  std::vector<int> image(n, -1);
  if (auto it = half.faces.find(group::symmetry); it != half.faces.end())
    for (int r = 0; r < it->second.rows(); ++r)
      for (int k = 0; k < 3; ++k) image[it->second(r, k)] = it->second(r, k);
  int next = n;
  for (int v = 0; v < n; ++v)
    if (image[v] < 0) image[v] = next++;

  Mesh full;
  full.half = false;
  full.nodes.resize(next, 3);
  full.nodes.topRows(n) = half.nodes;
  for (int v = 0; v < n; ++v)
    if (image[v] >= n) full.nodes.row(image[v]) << W - half.nodes(v, 0), half.nodes(v, 1), half.nodes(v, 2);

  // A reflection flips orientation: swapping two nodes restores it.
  const int t = half.numTets();
  full.tets.resize(2 * t, 4);
  full.tets.topRows(t) = half.tets;
  for (int e = 0; e < t; ++e)
    full.tets.row(t + e) << image[half.tets(e, 0)], image[half.tets(e, 2)],
        image[half.tets(e, 1)], image[half.tets(e, 3)];

  for (const auto& [name, tris] : half.faces) {
    if (name == group::symmetry) continue;
    TriArray both(2 * tris.rows(), 3);
    both.topRows(tris.rows()) = tris;
    for (int r = 0; r < tris.rows(); ++r)
      both.row(tris.rows() + r) << image[tris(r, 0)], image[tris(r, 2)], image[tris(r, 1)];
    full.faces[name] = std::move(both);
  }
  return full;
}

}  // namespace groove::detail

