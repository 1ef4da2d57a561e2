#pragma once
// FaceDofs (private to solver/src): how the implicit integrator splits the dofs.
// The contact face (every contact node's free tangential dofs and its u_z) is
// fixed for the run and trails the bulk in every factorization; which of its dofs
// are unknowns depends on the unilateral contact: a closed node's u_z is known
// (z = 0) and carries the normal force, an open node's u_z is free.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "groove/solver/block.hpp"

namespace groove::detail {

class FaceDofs {
 public:
  explicit FaceDofs(const BlockModel& block);

  /// The unknowns and known dofs for the contact state `gap` (one per contact node).
  void classify(const std::vector<Gap>& gap);

  // Fixed for the run.
  std::vector<int> bulk;        ///< free dofs off the face (leading in the factorization)
  std::vector<int> face;        ///< face dofs (trailing): tangential ones, then every u_z
  std::vector<int> face_node;   ///< face index -> contact node
  std::vector<int> tslot_face;  ///< (contact node, k) -> face index of its tangential dof, or -1
  std::vector<int> zface;       ///< contact node -> face index of its u_z
  Eigen::MatrixX2d node_xy;     ///< contact node -> its (x, y)
  // For the contact state of the last classify().
  std::vector<int> known;   ///< plate y, symmetry x, u_z of the closed nodes
  std::vector<int> xface;   ///< face unknown a -> face index
  std::vector<int> xslot;   ///< face index -> face unknown, or -1
  std::vector<int> tslot;   ///< (contact node, k) -> face unknown of its tangential dof, or -1
  std::vector<int> gz_row;  ///< face unknown -> its node (the row of G_z), -1 for an open u_z
  std::vector<Gap> gap;     ///< per contact node
  std::string key;          ///< the contact state as a string: the face system changes with it

  int unknowns() const { return int(xface.size()); }
  /// f(node, k, l, a, b) for every pair (k, l) of a contact node's tangential unknowns
  /// a and b: where the friction's 2x2 blocks sit in the face Jacobian.
  template <class F>
  void forEachFrictionBlock(F&& f) const {
    for (int i = 0; i < nodes(); ++i) forEachFrictionBlockOf(i, f);
  }
  /// The same for one contact node.
  template <class F>
  void forEachFrictionBlockOf(int i, F&& f) const {
    for (int k = 0; k < 2; ++k) {
      const int a = tslot[2 * i + k];
      if (a < 0) continue;
      for (int l = 0; l < 2; ++l)
        if (const int b = tslot[2 * i + l]; b >= 0) f(i, k, l, a, b);
    }
  }
  int nodes() const { return int(zface.size()); }
  bool open(int node) const { return gap[node] == Gap::Open; }

 private:
  const BlockModel& block_;
};

}  // namespace groove::detail
