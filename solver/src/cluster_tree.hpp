#pragma once
// ClusterTree (private to solver/src): the contact-face nodes halved recursively,
// each cluster cut across its longer extent (x or y) into two of equal count,
// down to leaves of at most `leaf` nodes. The hierarchical face method
// (hodlr_face_system.cpp) keeps a dense block per leaf and a low-rank coupling
// between the two children of every cluster: on the face, two halves of a cluster
// couple through their common edge, so that rank grows with the edge's length and
// not with the cluster's area.
#include <Eigen/Core>
#include <vector>

namespace groove::detail {

class ClusterTree {
 public:
  struct Cluster {
    int begin = 0, end = 0;   ///< positions [begin, end) in order()
    int child[2] = {-1, -1};  ///< -1 for a leaf
    int level = 0;            ///< the root is level 0
  };

  /// `xy`: one row per face node. Ties in a coordinate go by node index, so the
  /// tree depends on the positions only.
  ClusterTree(const Eigen::MatrixX2d& xy, int leaf);

  /// Tree position -> face node: every cluster is a contiguous run of positions.
  const std::vector<int>& order() const { return order_; }
  /// Parents before their children; [0] is the root.
  const std::vector<Cluster>& clusters() const { return clusters_; }
  bool isLeaf(int c) const { return clusters_[c].child[0] < 0; }
  int levels() const { return levels_; }
  /// The clusters of each level, the root's first.
  const std::vector<std::vector<int>>& byLevel() const { return by_level_; }

 private:
  int split(const Eigen::MatrixX2d& xy, int begin, int end, int level, int leaf);
  std::vector<int> order_;
  std::vector<Cluster> clusters_;
  std::vector<std::vector<int>> by_level_;
  int levels_ = 0;
};

}  // namespace groove::detail
