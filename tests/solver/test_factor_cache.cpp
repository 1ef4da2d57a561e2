// FactorCache: what it keeps when full, and that a factorization made again is
// the one it evicted.
#include <gtest/gtest.h>
#include <omp.h>

#include "groove/geometry/generator.hpp"
#include "groove/solver/implicit_integrator.hpp"
#include "../../solver/src/face_dofs.hpp"
#include "../../solver/src/factor_cache.hpp"

using namespace groove;
using namespace groove::detail;

namespace {
struct SmallBlock {
  BlockModel block = [] {
    GrooveDesign g;
    g.L = 1.0;
    g.phi = 0;
    MeshOptions mo;
    mo.dx = 0.25;
    mo.half = true;
    return BlockModel(generateMesh(g, mo), g, Material{}, Friction{}, Loading{});
  }();
  fem::SparseMatrix K = block.bulk().stiffness(), C = block.bulk().viscosity();
  Eigen::VectorXd M = block.mass();
  FaceDofs dofs{block};
  ImplicitOptions opt;
  ImplicitStats stats;
  explicit SmallBlock(int capacity) {
    dofs.classify(std::vector<Gap>(dofs.nodes(), Gap::Closed));
    opt.cache = capacity;
    opt.face_solver = "dense";
  }
  FactorCache cache() { return FactorCache(K, C, M, dofs, opt, stats); }
};

std::vector<int> rungs(const FactorCache& c) {
  std::vector<int> r;
  for (const auto& [k, e] : c.entries()) r.push_back(k);
  return r;
}
}  // namespace

// Full, it evicts the rung farthest from the one it makes (not the least recently
// used): with {0, 5, 4} cached (0 the oldest), making 1 evicts 5, so 0 is still
// there when the step comes back to it.
TEST(FactorCache, EvictsTheRungFarthestFromTheOneItMakes) {
  SmallBlock b(3);
  FactorCache cache = b.cache();
  auto d = [](int k) { return 1e-3 * std::exp2(k / 2.0); };
  for (int k : {0, 5, 4, 1}) cache.at(k, d(k));
  EXPECT_EQ(rungs(cache), (std::vector<int>{0, 1, 4}));
  cache.at(0, d(0));
  EXPECT_EQ(b.stats.factorizations, 4);
  // Ties go to the least recently used: 4 and 0 are 2 from 2, and 4 is older.
  cache.at(2, d(2));
  EXPECT_EQ(rungs(cache), (std::vector<int>{0, 1, 2}));
}

// A factorization evicted and made again is the same to every digit (the same
// matrix, ordering and symbolic analysis), so a cache cut by memory changes the
// work, not the solves.
TEST(FactorCache, AFactorizationMadeAgainIsTheSame) {
  SmallBlock b(1);
  FactorCache cache = b.cache();
  const int n = int(b.dofs.bulk.size() + b.dofs.face.size());
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  Eigen::VectorXd y;
  const Eigen::VectorXd g0 = cache.at(0, 0.01).schur.condense(r, y);
  cache.at(3, 0.03);
  const Eigen::VectorXd g1 = cache.at(0, 0.01).schur.condense(r, y);
  EXPECT_EQ(b.stats.factorizations, 3);
  EXPECT_EQ((g1 - g0).cwiseAbs().maxCoeff(), 0.0);
}

// A factorization made ahead (on a thread of its own where the caller has two) takes
// its place against the capacity at once: the rung farthest from it goes when it is
// started, and it is not found until it joins. It is then the same to every digit as
// one made at once, and the caller has its threads back.
TEST(FactorCache, AFactorizationMadeAheadIsTheSameAndKeepsToTheCapacity) {
  auto d = [](int k) { return 1e-3 * std::exp2(k / 2.0); };
  SmallBlock direct(3);
  FactorCache ref = direct.cache();
  const int n = int(direct.dofs.bulk.size() + direct.dofs.face.size());
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  Eigen::VectorXd y;
  const Eigen::VectorXd g_ref = ref.at(1, d(1)).schur.condense(r, y);
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    SmallBlock b(3);
    FactorCache cache = b.cache();
    for (int k : {0, 5, 4}) cache.at(k, d(k));
    cache.makeAhead(1, d(1));
    EXPECT_EQ(rungs(cache), (std::vector<int>{0, 4})) << threads << " threads";
    EXPECT_TRUE(cache.full());
    EXPECT_EQ(cache.find(1), nullptr);
    EXPECT_EQ(cache.aheadRung(), 1);
    const Eigen::VectorXd g = cache.at(1, d(1)).schur.condense(r, y);
    EXPECT_EQ(omp_get_max_threads(), threads);
    EXPECT_EQ(rungs(cache), (std::vector<int>{0, 1, 4}));
    EXPECT_EQ(b.stats.factorizations, 4);
    EXPECT_EQ(b.stats.factorizations_ahead, 1);
    EXPECT_EQ((g - g_ref).cwiseAbs().maxCoeff(), 0.0);
    // Started ahead for one rung, made for another: the first joins, then the
    // second is made at once (evicting the farthest from it).
    cache.makeAhead(7, d(7));
    EXPECT_EQ(rungs(cache), (std::vector<int>{1, 4}));
    cache.at(2, d(2));
    EXPECT_EQ(rungs(cache), (std::vector<int>{1, 2, 4}));
    EXPECT_EQ(b.stats.factorizations, 6);
    EXPECT_EQ(b.stats.factorizations_ahead, 2);
  }
  omp_set_num_threads(saved);
}
