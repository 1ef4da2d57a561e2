#include "leading_sweeps.hpp"

#include <cholmod.h>

#include <queue>
#include <utility>

#include "dense_kernels.hpp"
#include "dense_lapack.hpp"

namespace groove::detail {

namespace {
extern "C" {
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy, std::size_t);
void sgemv_(const char* trans, const int* m, const int* n, const float* alpha, const float* a,
            const int* lda, const float* x, const int* incx, const float* beta, float* y,
            const int* incy, std::size_t);
}
// OpenBLAS's gemv takes its work buffer from the stack up to a few hundred entries
// (no lock), so it stays; its trsv always locks (dense_kernels.hpp).
void gemv(const char* trans, int m, int n, double alpha, const double* a, int lda, const double* x,
          double beta, double* y) {
  const int one = 1;
  dgemv_(trans, &m, &n, &alpha, a, &lda, x, &one, &beta, y, &one, 1);
}
void gemv(const char* trans, int m, int n, float alpha, const float* a, int lda, const float* x,
          float beta, float* y) {
  const int one = 1;
  sgemv_(trans, &m, &n, &alpha, a, &lda, x, &one, &beta, y, &one, 1);
}

// The top's panels are the separators nearest the face, few but the larger part of
// the flops: their products with the rows below are cut into blocks of kRows rows,
// shared among threads (a fixed cut: the same digits on any thread count). A task's
// panels take their product in one block.
constexpr int kRows = 256;

// One supernode of the forward sweep: x_k <- L_kk^-1 x_k, and t = L_rk x_k, what
// its rows below are to lose, in blocks of `rows` rows (side by side if `parallel`).
template <class T>
void forwardPanel(const LeadingPanel<T>& P, T* x, std::vector<T>& t, int rows, bool parallel) {
  kernels::lowerSolve(P.nc, P.Ld, P.nsrow, x + P.k1);
  t.resize(std::size_t(P.m));
  const int nblock = (P.m + rows - 1) / rows;
  const unsigned csr = callerMode();
#pragma omp parallel for schedule(static) if (parallel && nblock > 1)
  for (int c = 0; c < nblock; ++c) {
    const CallerMode mode(csr);
    const int r0 = c * rows, mr = std::min(rows, P.m - r0);
    gemv("N", mr, P.nc, T(1), P.Ld + P.nc + r0, P.nsrow, x + P.k1, T(0), t.data() + r0);
  }
}

// One supernode of a task's back sweep, its rows below final: x_k <- L_kk^-T (x_k - L_rk^T x_r).
template <class T>
void backPanel(const LeadingPanel<T>& P, T* x, std::vector<T>& t) {
  if (P.m > 0) {
    t.resize(std::size_t(P.m));
    for (int i = 0; i < P.m; ++i) t[i] = x[P.rows[i]];
    gemv("T", P.m, P.nc, T(-1), P.Ld + P.nc, P.nsrow, t.data(), T(1), x + P.k1);
  }
  kernels::lowerTransposedSolve(P.nc, P.Ld, P.nsrow, x + P.k1);
}

// A top panel's back sweep: x_k -= L_rk^T x_r as one partial sum per block of kRows
// rows, added in block order.
template <class T>
void backTopPanel(const LeadingPanel<T>& P, T* x, std::vector<T>& t, std::vector<T>& part, bool parallel) {
  const int nblock = (P.m + kRows - 1) / kRows;
  t.resize(std::size_t(P.m));
  for (int i = 0; i < P.m; ++i) t[i] = x[P.rows[i]];
  part.assign(std::size_t(nblock) * std::size_t(P.nc), T(0));
  const unsigned csr = callerMode();
#pragma omp parallel for schedule(static) if (parallel && nblock > 1)
  for (int c = 0; c < nblock; ++c) {
    const CallerMode mode(csr);
    const int r0 = c * kRows, mr = std::min(kRows, P.m - r0);
    gemv("T", mr, P.nc, T(1), P.Ld + P.nc + r0, P.nsrow, t.data() + r0, T(0),
         part.data() + std::size_t(c) * std::size_t(P.nc));
  }
  for (int c = 0; c < nblock; ++c)
    for (int j = 0; j < P.nc; ++j) x[P.k1 + j] -= part[std::size_t(c) * std::size_t(P.nc) + j];
  kernels::lowerTransposedSolve(P.nc, P.Ld, P.nsrow, x + P.k1);
}

// The cut's grain: subtrees are split until none holds more than this share of the
// flops, then dealt to kTasks tasks heaviest first (each to the lightest so far).
constexpr double kGrain = 1.0 / 64;
constexpr int kTasks = 16;
// Sweeps of fewer flops stay on the caller's thread: a few milliseconds would not pay
// the forks and joins (on a busy machine each join can wait a whole time slice).
// The tasks and blocks are the same either way, and so are the digits.
constexpr double kParallelFlops = 2e7;
}  // namespace

template <class T>
Supernodes<T> supernodesOf(const cholmod_factor* L, const T* x) {
  return {static_cast<const int*>(L->super), static_cast<const int*>(L->pi), static_cast<const int*>(L->px),
          static_cast<const int*>(L->s), x, int(L->nsuper)};
}

namespace {
constexpr int kTop = -2;  // a supernode's task: the top

// The forest of the leading supernodes: a supernode's parent holds the first row below
// its columns; the one that straddles the boundary (in the top from the start), and
// any whose parent is it or trailing, are roots. w: a supernode's flops in a sweep,
// W: its subtree's.
struct Forest {
  std::vector<int> parent, task;  // task: -1 unassigned, kTop
  std::vector<double> w, W;
  std::vector<std::vector<int>> children;
  double total = 0;
};

Forest forestOf(const Supernodes<double>& sn, int nlead, int nb, int n) {
  std::vector<int> owner(std::size_t(n), -1);  // column -> its supernode
  for (int k = 0; k < sn.n; ++k)
    for (int j = sn.super[k]; j < sn.super[k + 1]; ++j) owner[j] = k;
  Forest f;
  const auto m = static_cast<std::size_t>(nlead);
  f.parent.assign(m, -1);
  f.task.assign(m, -1);
  f.w.assign(m, 0.0);
  f.W.assign(m, 0.0);
  f.children.resize(m);
  for (int k = 0; k < nlead; ++k) {
    const LeadingPanel<double> P = sn.panel(k, nb);
    f.w[k] = double(P.nc) * double(P.nc + 2 * P.m);
    f.total += f.w[k];
    if (sn.super[k + 1] > nb) {
      f.task[k] = kTop;
      continue;
    }
    if (P.m == 0) continue;
    const int p = owner[*std::min_element(P.rows, P.rows + P.m)];
    if (p < nlead && sn.super[p + 1] <= nb) {
      f.parent[k] = p;
      f.children[p].push_back(k);
    }
  }
  for (int k = 0; k < nlead; ++k) {  // (a parent comes after its children)
    f.W[k] += f.w[k];
    if (f.parent[k] >= 0) f.W[f.parent[k]] += f.W[k];
  }
  return f;
}

// Splits the heaviest subtree (its root to the top) until each holds at most the
// grain, then deals the subtrees, heaviest first, to the lightest of kTasks tasks; the
// rest of each subtree follows its root.
void cut(Forest& f) {
  const int nlead = int(f.w.size());
  std::priority_queue<std::pair<double, int>> heavy;  // (weight, -root)
  std::vector<int> roots;                             // heaviest first
  for (int k = 0; k < nlead; ++k)
    if (f.parent[k] < 0 && f.task[k] != kTop) heavy.push({f.W[k], -k});
  while (!heavy.empty()) {
    const int r = -heavy.top().second;
    heavy.pop();
    if (f.W[r] <= kGrain * f.total || f.children[r].empty()) {
      roots.push_back(r);
      continue;
    }
    f.task[r] = kTop;
    for (int c : f.children[r]) heavy.push({f.W[c], -c});
  }
  std::vector<double> load(kTasks, 0.0);
  for (int r : roots) {
    const int b = int(std::min_element(load.begin(), load.end()) - load.begin());
    load[b] += f.W[r];
    f.task[r] = b;
  }
  for (int k = nlead; k-- > 0;)
    if (f.task[k] == -1) f.task[k] = f.task[f.parent[k]];  // (a root has its task already)
}
}  // namespace

LeadingSweeps::LeadingSweeps(const cholmod_factor* L, int nb) : nb_(nb) {
  const Supernodes<double> sn = supernodesOf<double>(L, nullptr);
  const int n = int(L->n);
  int nlead = 0;
  while (nlead < sn.n && sn.leading(nlead, nb)) ++nlead;
  Forest f = forestOf(sn, nlead, nb, n);
  cut(f);
  std::vector<std::vector<int>> tasks(kTasks);
  double top = 0;
  for (int k = 0; k < nlead; ++k) {
    if (f.task[k] == kTop) {
      top_.push_back(k);
      top += f.w[k];
    } else {
      tasks[f.task[k]].push_back(k);
    }
  }
  for (auto& t : tasks)
    if (!t.empty()) tasks_.push_back(std::move(t));
  top_share_ = f.total > 0 ? top / f.total : 0.0;
  parallel_ = f.total >= kParallelFlops;

  // The rows the tasks send to: the top's leading columns and the trailing block.
  slot_.assign(std::size_t(n), -1);
  auto addSlot = [&](int row) {
    slot_[row] = int(slot_row_.size());
    slot_row_.push_back(row);
  };
  for (int k : top_)
    for (int j = sn.super[k]; j < std::min(sn.super[k + 1], nb); ++j) addSlot(j);
  for (int j = nb; j < n; ++j) addSlot(j);
}

template <class T>
void LeadingSweeps::forward(const Supernodes<T>& sn, T* x) const {
  const int ntask = int(tasks_.size()), ns = int(slot_row_.size());
  std::vector<T> sent(std::size_t(ntask) * std::size_t(ns), T(0));
  const unsigned csr = callerMode();
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int i = 0; i < ntask; ++i) {
    const CallerMode mode(csr);
    std::vector<T> t;
    T* mine = sent.data() + std::size_t(i) * std::size_t(ns);
    for (int k : tasks_[i]) {
      const LeadingPanel<T> P = sn.panel(k, nb_);
      forwardPanel(P, x, t, std::max(P.m, 1), false);
      for (int q = 0; q < P.m; ++q) {
        const int r = P.rows[q], e = slot_[r];
        if (e < 0)
          x[r] -= t[q];
        else
          mine[e] += t[q];
      }
    }
  }
  for (int i = 0; i < ntask; ++i) {
    const T* theirs = sent.data() + std::size_t(i) * std::size_t(ns);
    for (int e = 0; e < ns; ++e) x[slot_row_[e]] -= theirs[e];
  }
  std::vector<T> t;
  for (int k : top_) {
    const LeadingPanel<T> P = sn.panel(k, nb_);
    forwardPanel(P, x, t, kRows, parallel_);
    for (int q = 0; q < P.m; ++q) x[P.rows[q]] -= t[q];
  }
}

template <class T>
void LeadingSweeps::back(const Supernodes<T>& sn, T* x) const {
  std::vector<T> t, part;
  for (auto k = top_.rbegin(); k != top_.rend(); ++k) backTopPanel(sn.panel(*k, nb_), x, t, part, parallel_);
  const int ntask = int(tasks_.size());
  const unsigned csr = callerMode();
#pragma omp parallel for schedule(dynamic, 1) if (parallel_)
  for (int i = 0; i < ntask; ++i) {
    const CallerMode mode(csr);
    std::vector<T> ti;
    for (auto k = tasks_[i].rbegin(); k != tasks_[i].rend(); ++k) backPanel(sn.panel(*k, nb_), x, ti);
  }
}

template Supernodes<double> supernodesOf(const cholmod_factor*, const double*);
template Supernodes<float> supernodesOf(const cholmod_factor*, const float*);
template void LeadingSweeps::forward(const Supernodes<double>&, double*) const;
template void LeadingSweeps::forward(const Supernodes<float>&, float*) const;
template void LeadingSweeps::back(const Supernodes<double>&, double*) const;
template void LeadingSweeps::back(const Supernodes<float>&, float*) const;

}  // namespace groove::detail
