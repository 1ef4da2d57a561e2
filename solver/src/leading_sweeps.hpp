#pragma once
// The triangular sweeps of SchurFactor's condense and expand over the leading
// columns of a face-last supernodal factor, shared among threads.
//
// The leading supernodes form a forest (the supernodal elimination tree, its roots
// hanging on the trailing block). LeadingSweeps cuts it once, from the structure
// alone, into `tasks` (disjoint subtrees, each closed under descendants) and `top`
// (their ancestors and the supernode that straddles the boundary). In the forward
// sweep the tasks run side by side: a task writes its own rows directly and adds what
// it sends to a top or trailing row into a buffer of its own; the buffers are then
// applied in task order and the top runs after them. In the back sweep the top runs
// first and the tasks then only read rows that are final. The cut and every
// summation order are fixed by the factor, never by the thread count, so a sweep
// gives the same digits on any number of threads.
#include <algorithm>
#include <vector>

struct cholmod_factor_struct;  // cholmod_factor

namespace groove::detail {

// One supernode's columns in the leading block: k1 .. k1 + nc (nc < the supernode's
// width where it straddles the boundary), its nsrow x width values Ld (column-major),
// and the rows below those columns.
template <class T>
struct LeadingPanel {
  int k1, nc, nsrow, m;
  const T* Ld;
  const int* rows;
};

// A supernodal factor's structure with its values in precision T.
template <class T>
struct Supernodes {
  const int *super, *pi, *px, *s;
  const T* x;
  int n;
  bool leading(int k, int nb) const { return super[k] < nb; }
  LeadingPanel<T> panel(int k, int nb) const {
    const int k1 = super[k], nc = std::min(super[k + 1], nb) - k1, nsrow = pi[k + 1] - pi[k];
    return {k1, nc, nsrow, nsrow - nc, x + px[k], s + pi[k] + nc};
  }
};

/// L's structure with the values x (L's own or a copy in another precision).
template <class T>
Supernodes<T> supernodesOf(const cholmod_factor_struct* L, const T* x);

class LeadingSweeps {
 public:
  LeadingSweeps() = default;
  /// The cut of L's leading supernodes (those with columns below nb).
  LeadingSweeps(const cholmod_factor_struct* L, int nb);
  /// x <- L_bb^-1 x over the leading entries; the trailing ones pick up -L_tb x_b.
  template <class T>
  void forward(const Supernodes<T>& sn, T* x) const;
  /// x_b <- L_bb^-T (x_b - L_tb^T x_t), with the trailing entries x_t given.
  template <class T>
  void back(const Supernodes<T>& sn, T* x) const;
  /// The share of the sweeps' flops left to one thread (the top).
  double topShare() const { return top_share_; }
  int tasks() const { return int(tasks_.size()); }
  /// Whether the sweeps are large enough to share (the same digits either way).
  bool parallel() const { return parallel_; }

 private:
  int nb_ = 0;
  std::vector<std::vector<int>> tasks_;  // supernodes, ascending
  std::vector<int> top_;                 // ascending
  std::vector<int> slot_;                // row -> its buffer entry (top and trailing rows), else -1
  std::vector<int> slot_row_;            // buffer entry -> row
  double top_share_ = 0;
  bool parallel_ = false;
};

}  // namespace groove::detail
