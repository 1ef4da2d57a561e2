#include "cluster_tree.hpp"

#include <algorithm>
#include <numeric>

namespace groove::detail {

ClusterTree::ClusterTree(const Eigen::MatrixX2d& xy, int leaf) {
  order_.resize(xy.rows());
  std::iota(order_.begin(), order_.end(), 0);
  if (!order_.empty()) split(xy, 0, int(order_.size()), 0, std::max(leaf, 1));
  by_level_.assign(levels_, {});
  for (int c = 0; c < int(clusters_.size()); ++c) by_level_[clusters_[c].level].push_back(c);
}

int ClusterTree::split(const Eigen::MatrixX2d& xy, int begin, int end, int level, int leaf) {
  const int c = int(clusters_.size());
  clusters_.push_back({begin, end, {-1, -1}, level});
  levels_ = std::max(levels_, level + 1);
  if (end - begin <= leaf) return c;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (int p = begin; p < end; ++p) {
    lo = lo.cwiseMin(xy.row(order_[p]).transpose());
    hi = hi.cwiseMax(xy.row(order_[p]).transpose());
  }
  const int k = (hi - lo)[1] > (hi - lo)[0] ? 1 : 0;
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int a, int b) {
    return xy(a, k) < xy(b, k) || (xy(a, k) == xy(b, k) && a < b);
  });
  // Within each half the order is that of the children's own splits.
  const int c0 = split(xy, begin, mid, level + 1, leaf);
  const int c1 = split(xy, mid, end, level + 1, leaf);
  clusters_[c].child[0] = c0;
  clusters_[c].child[1] = c1;
  return c;
}

}  // namespace groove::detail
