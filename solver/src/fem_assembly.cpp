#include "groove/solver/fem/assembly.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace groove::fem {

Tet4Coords elementCoords(const Mesh& mesh, int e) {
  Tet4Coords x;
  for (int a = 0; a < 4; ++a) x.row(a) = mesh.nodes.row(mesh.tets(e, a));
  return x;
}

Tet4Mesh::Tet4Mesh(const Mesh& mesh) : num_nodes_(mesh.numNodes()), tets_(mesh.tets) {
  const int ne = mesh.numTets();
  grad_.resize(ne);
  volume_.resize(ne);
  bool failed = false;
#pragma omp parallel for schedule(static)
  for (int e = 0; e < ne; ++e) {
    const Tet4Coords x = elementCoords(mesh, e);
    try {
      grad_[e] = tet4Gradients(x);
    } catch (const std::invalid_argument&) {  // an exception may not leave the region
#pragma omp atomic write
      failed = true;
    }
    volume_[e] = tet4Volume(x);
  }
  if (failed) throw std::invalid_argument("Tet4Mesh: the mesh has a degenerate or inverted tetrahedron");
  // node -> (element, local node), counting sort: element order within each node
  inc_offset_.assign(num_nodes_ + 1, 0);
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < 4; ++a) {
      const int n = tets_(e, a);
      if (n < 0 || n >= num_nodes_) throw std::invalid_argument("Tet4Mesh: tet node index out of range");
      ++inc_offset_[n + 1];
    }
  for (int n = 0; n < num_nodes_; ++n) inc_offset_[n + 1] += inc_offset_[n];
  inc_elem_.resize(4 * static_cast<size_t>(ne));
  inc_local_.resize(inc_elem_.size());
  std::vector<int> fill(inc_offset_.begin(), inc_offset_.end() - 1);
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < 4; ++a) {
      const int k = fill[tets_(e, a)]++;
      inc_elem_[k] = e;
      inc_local_[k] = a;
    }
}

SparseMatrix Tet4Mesh::assemble(const Isotropic& law) const {
  const int nn = num_nodes_;
  // 1. Node graph: sorted neighbours (self included) of every node.
  std::vector<std::vector<int>> nbr(nn);
#pragma omp parallel for schedule(static)
  for (int n = 0; n < nn; ++n) {
    auto& v = nbr[n];
    for (int k = inc_offset_[n]; k < inc_offset_[n + 1]; ++k)
      for (int b = 0; b < 4; ++b) v.push_back(tets_(inc_elem_[k], b));
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  // 2. CSC pattern: column 3n+j holds rows 3m+i for every neighbour m, i = 0..2.
  std::vector<long long> col_start(nn + 1, 0);
  for (int n = 0; n < nn; ++n) col_start[n + 1] = col_start[n] + 9LL * static_cast<long long>(nbr[n].size());
  SparseMatrix K(3 * nn, 3 * nn);
  K.resizeNonZeros(static_cast<Eigen::Index>(col_start[nn]));
  auto* outer = K.outerIndexPtr();
  auto* inner = K.innerIndexPtr();
  double* val = K.valuePtr();
  const double mu = 0.5 * law.two_mu, lambda = law.lambda;
  // 3. Values: node n's three columns, summed over its incident elements (no atomics).
#pragma omp parallel for schedule(dynamic, 256)
  for (int n = 0; n < nn; ++n) {
    const auto& v = nbr[n];
    const long long deg = static_cast<long long>(v.size());
    for (int j = 0; j < 3; ++j) {
      const long long c0 = col_start[n] + 3 * deg * j;
      outer[3 * n + j] = static_cast<int>(c0);
      for (long long m = 0; m < deg; ++m)
        for (int i = 0; i < 3; ++i) {
          inner[c0 + 3 * m + i] = 3 * v[m] + i;
          val[c0 + 3 * m + i] = 0.0;
        }
    }
    for (int k = inc_offset_[n]; k < inc_offset_[n + 1]; ++k) {
      const int e = inc_elem_[k], a = inc_local_[k];
      const Tet4Grad& g = grad_[e];
      const double V = volume_[e];
      for (int b = 0; b < 4; ++b) {
        const long long m = std::lower_bound(v.begin(), v.end(), tets_(e, b)) - v.begin();
        const double gab = g.row(a).dot(g.row(b));
        // A_(bi)(aj) = V [mu (delta_ij g_b.g_a + g_bj g_ai) + lambda g_bi g_aj]
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i)
            val[col_start[n] + 3 * deg * j + 3 * m + i] +=
                V * (mu * ((i == j ? gab : 0.0) + g(b, j) * g(a, i)) + lambda * g(b, i) * g(a, j));
      }
    }
  }
  outer[3 * nn] = static_cast<int>(col_start[nn]);
  return K;
}

SparseMatrix assembleIsotropic(const Mesh& mesh, const Isotropic& law) { return Tet4Mesh(mesh).assemble(law); }

SparseMatrix assembleStiffness(const Mesh& mesh, const Material& m) {
  return assembleIsotropic(mesh, Isotropic::elastic(m));
}

SparseMatrix assembleViscosity(const Mesh& mesh, const Material& m) {
  return assembleIsotropic(mesh, Isotropic::viscous(m));
}

Eigen::VectorXd lumpedMass(const Mesh& mesh, double rho) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(3 * mesh.numNodes());
  for (int e = 0; e < mesh.numTets(); ++e) {
    const double share = rho * tet4Volume(elementCoords(mesh, e)) / 4.0;
    for (int a = 0; a < 4; ++a) m.segment<3>(3 * mesh.tets(e, a)).array() += share;
  }
  return m;
}

double meshVolume(const Mesh& mesh) {
  double v = 0.0;
  for (int e = 0; e < mesh.numTets(); ++e) v += tet4Volume(elementCoords(mesh, e));
  return v;
}

namespace {
// Area-weighted outward normal A n = (x1-x0) x (x2-x0) / 2 of triangle k.
Eigen::Vector3d areaNormal(const Mesh& mesh, const TriArray& tri, int k) {
  const Eigen::Vector3d x0 = mesh.nodes.row(tri(k, 0)).transpose();
  const Eigen::Vector3d x1 = mesh.nodes.row(tri(k, 1)).transpose();
  const Eigen::Vector3d x2 = mesh.nodes.row(tri(k, 2)).transpose();
  return 0.5 * (x1 - x0).cross(x2 - x0);
}
}  // namespace

double faceArea(const Mesh& mesh, const std::string& group) {
  const TriArray& tri = mesh.faces.at(group);
  double a = 0.0;
  for (int k = 0; k < tri.rows(); ++k) a += areaNormal(mesh, tri, k).norm();
  return a;
}

Eigen::VectorXd pressureLoad(const Mesh& mesh, const std::string& group, double p) {
  const TriArray& tri = mesh.faces.at(group);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * mesh.numNodes());
  for (int k = 0; k < tri.rows(); ++k) {
    const Eigen::Vector3d share = -p * areaNormal(mesh, tri, k) / 3.0;
    for (int a = 0; a < 3; ++a) f.segment<3>(3 * tri(k, a)) += share;
  }
  return f;
}

}  // namespace groove::fem
