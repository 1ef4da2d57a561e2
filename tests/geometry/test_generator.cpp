// The generator's mesh: exact volume and contact area, orientation, counts, the node
// planes the design needs, mirror symmetry, continuity in the design, grading.
#include <gtest/gtest.h>

#include <omp.h>

#include <thread>

#include "groove/geometry/generator.hpp"
#include "groove/geometry/mesh_stats.hpp"
#include "mesh_checks.hpp"

namespace groove {
namespace {

using test::hasLevel;
using test::levels;

GrooveDesign design(int nx, double phi, double depth, double L = 1.0) {
  GrooveDesign g;
  g.L = L;
  g.nx = nx;
  g.phi = phi;
  g.depth = depth;
  return g;
}
MeshOptions options(double dx, bool half = false, double grading = 1.0) {
  MeshOptions o;
  o.dx = dx;
  o.half = half;
  o.grading = grading;
  return o;
}

// Designs whose dimensions are not multiples of dx, below and above the plate edge.
const GrooveDesign kCases[] = {design(3, 0.5, 0.5), design(2, 0.3, 0.37, 0.9),
                               design(3, 0.41, 0.71, 0.7), design(1, 0.2, 0.2, 0.5)};

TEST(Generator, VolumeAndContactAreaAreExact) {
  for (const GrooveDesign& g : kCases) {
    for (bool half : {false, true}) {
      const Mesh m = generateMesh(g, options(1.0 / 16.0, half));
      const double part = half ? 0.5 : 1.0;
      const double volume = g.L * g.W * g.H - g.phi * g.W * g.depth * g.L;
      EXPECT_NEAR(test::meshVolume(m), part * volume, 1e-12 * volume) << g.nx << " " << g.phi;
      const double contact = g.L * g.W * (1.0 - g.phi);
      EXPECT_NEAR(test::area(m, m.faces.at(group::contact)), part * contact, 1e-12 * contact);
      const MeshStats s = meshStats(m);
      EXPECT_NEAR(s.volume, part * volume, 1e-12 * volume);
      EXPECT_NEAR(s.contact_area, part * contact, 1e-12 * contact);
      EXPECT_EQ(s.nodes, m.numNodes());
      EXPECT_EQ(s.tets, m.numTets());
      EXPECT_EQ(m.half, half);
    }
  }
}

TEST(Generator, EveryTetIsPositivelyOriented) {
  for (const GrooveDesign& g : kCases) {
    const Mesh m = generateMesh(g, options(1.0 / 16.0, false, 1.3));
    for (int e = 0; e < m.numTets(); ++e) ASSERT_GT(test::tetVolume(m, e), 0.0) << "tet " << e;
    for (int e = 0; e < m.numTets(); ++e)
      for (int k = 0; k < 4; ++k) ASSERT_TRUE(m.tets(e, k) >= 0 && m.tets(e, k) < m.numNodes());
  }
}

TEST(Generator, UniformFlatBlockIsCubesOfSixTets) {
  GrooveDesign g = design(3, 0.0, 0.0, 2.0);
  const double dx = 1.0 / 8.0;
  const Mesh m = generateMesh(g, options(dx));
  const long nx = 8, ny = 16, nz = 8;  // W/dx, L/dx, H/dx
  EXPECT_EQ(m.numNodes(), (nx + 1) * (ny + 1) * (nz + 1));
  EXPECT_EQ(m.numTets(), 6 * nx * ny * nz);
  // Every node on the dx lattice.
  for (int i = 0; i < m.numNodes(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(m.nodes(i, k) / dx, std::round(m.nodes(i, k) / dx), 1e-9);
  EXPECT_EQ(m.faces.at(group::groove).rows(), 0);
  EXPECT_NEAR(meshStats(m).contact_area, g.L * g.W, 1e-12);
  // A cube split into 6 tets: quality well above a sliver's.
  EXPECT_GT(meshStats(m).min_quality, 0.5);
}

TEST(Generator, ContactFaceIsOneStripPerPillar) {
  for (int nx = 1; nx <= 4; ++nx) {
    const GrooveDesign g = design(nx, 0.4, 0.3, 0.5);
    const double dx = 1.0 / (8.0 * nx);
    EXPECT_EQ(test::components(generateMesh(g, options(dx)).faces.at(group::contact)), nx);
    EXPECT_EQ(test::components(generateMesh(g, options(dx, true)).faces.at(group::contact)),
              (nx + 1) / 2);
  }
}

TEST(Generator, NodesLieOnPillarWallsGrooveFloorAndPlateEdge) {
  for (const GrooveDesign& g : kCases) {
    const Mesh m = generateMesh(g, options(1.0 / 16.0));
    EXPECT_TRUE(hasLevel(m, 2, g.depth)) << "z = d";
    EXPECT_TRUE(hasLevel(m, 2, 0.5 * g.H)) << "z = H/2";
    EXPECT_TRUE(hasLevel(m, 0, 0.5 * g.W)) << "x = W/2";
    for (int i = 0; i < g.nx; ++i) {
      EXPECT_TRUE(hasLevel(m, 0, g.pillarCentre(i) - 0.5 * g.pillarWidth())) << "wall " << i;
      EXPECT_TRUE(hasLevel(m, 0, g.pillarCentre(i) + 0.5 * g.pillarWidth())) << "wall " << i;
    }
  }
}

// Node coordinates rounded to a lattice far finer than any cell, as a set.
using Point = std::array<long long, 3>;
Point key(const Eigen::RowVector3d& x) {
  return {std::llround(x[0] * 1e9), std::llround(x[1] * 1e9), std::llround(x[2] * 1e9)};
}

TEST(Generator, FullMeshIsTheMirroredHalfMesh) {
  for (const GrooveDesign& g : {design(3, 0.5, 0.5), design(2, 0.3, 0.37, 0.9)}) {
    const MeshOptions o = options(1.0 / 16.0, false, 1.2);
    const Mesh full = generateMesh(g, o);
    MeshOptions oh = o;
    oh.half = true;
    const Mesh half = generateMesh(g, oh);

    // The half and its mirror image, as sets of points and of tets by their points.
    std::set<Point> half_nodes;
    std::set<std::array<Point, 4>> half_tets;
    for (int i = 0; i < half.numNodes(); ++i) {
      Eigen::RowVector3d x = half.nodes.row(i), y = x;
      y[0] = g.W - x[0];
      half_nodes.insert(key(x));
      half_nodes.insert(key(y));
    }
    for (int e = 0; e < half.numTets(); ++e)
      for (bool mirror : {false, true}) {
        std::array<Point, 4> t;
        for (int k = 0; k < 4; ++k) {
          Eigen::RowVector3d x = half.nodes.row(half.tets(e, k));
          if (mirror) x[0] = g.W - x[0];
          t[k] = key(x);
        }
        std::sort(t.begin(), t.end());
        half_tets.insert(t);
      }
    std::set<Point> full_nodes;
    std::set<std::array<Point, 4>> full_tets;
    for (int i = 0; i < full.numNodes(); ++i) full_nodes.insert(key(full.nodes.row(i)));
    for (int e = 0; e < full.numTets(); ++e) {
      std::array<Point, 4> t;
      for (int k = 0; k < 4; ++k) t[k] = key(full.nodes.row(full.tets(e, k)));
      std::sort(t.begin(), t.end());
      full_tets.insert(t);
    }
    EXPECT_EQ(full_nodes.size(), static_cast<std::size_t>(full.numNodes())) << "duplicate nodes";
    EXPECT_EQ(full_tets.size(), static_cast<std::size_t>(full.numTets()));
    EXPECT_EQ(full.numTets(), 2 * half.numTets());
    EXPECT_TRUE(full_nodes == half_nodes);
    EXPECT_TRUE(full_tets == half_tets);
  }
}

// A tiny design change at fixed cell counts moves nodes a tiny bit and keeps the
// connectivity: the optimizer sees a smooth mesh.
TEST(Generator, NodesMoveContinuouslyWithPhiAndDepth) {
  const GrooveDesign base = design(3, 0.5, 0.37, 0.8);
  const MeshOptions o = options(1.0 / 16.0, false, 1.2);
  const Mesh m0 = generateMesh(base, o);
  for (int which = 0; which < 2; ++which) {
    GrooveDesign g = base;
    (which == 0 ? g.phi : g.depth) += 1e-7;
    const Mesh m1 = generateMesh(g, o);
    ASSERT_EQ(m1.numNodes(), m0.numNodes());
    ASSERT_EQ(m1.numTets(), m0.numTets());
    EXPECT_TRUE(m1.tets == m0.tets);
    const double move = (m1.nodes - m0.nodes).cwiseAbs().maxCoeff();
    EXPECT_GT(move, 0.0);
    EXPECT_LT(move, 1e-6) << (which == 0 ? "phi" : "depth");
  }
}

TEST(Generator, GradingRefinesTowardContactAndPlateEdge) {
  const GrooveDesign g = design(1, 0.5, 0.5, 2.0);
  const double dx = 1.0 / 40.0, ratio = 1.2;
  const Mesh uniform = generateMesh(g, options(dx, true));
  const Mesh graded = generateMesh(g, options(dx, true, ratio));
  EXPECT_LT(graded.numTets(), uniform.numTets() / 4);

  // z: [0, H/2] and [H/2, H] fine at z = 0 and at H/2, coarse in between.
  const std::vector<double> z = levels(graded, 2);
  std::vector<double> h;
  for (std::size_t i = 0; i + 1 < z.size(); ++i) h.push_back(z[i + 1] - z[i]);
  EXPECT_NEAR(h.front(), dx, 0.2 * dx);  // at the contact face
  const auto at_plate = std::find_if(z.begin(), z.end(), [](double v) { return std::abs(v - 0.5) < 1e-12; });
  ASSERT_NE(at_plate, z.end());
  const std::size_t p = at_plate - z.begin();
  EXPECT_NEAR(h[p - 1], dx, 0.2 * dx);  // both sides of the plate edge
  EXPECT_NEAR(h[p], dx, 0.2 * dx);
  EXPECT_GT(*std::max_element(h.begin(), h.end()), 4.0 * dx);
  for (std::size_t i = 0; i + 1 < h.size(); ++i)  // neighbours differ by about the ratio
    EXPECT_LT(std::max(h[i], h[i + 1]) / std::min(h[i], h[i + 1]), ratio * 1.1) << i;

  // y: growing away from the plate, y = 0.
  const std::vector<double> y = levels(graded, 1);
  EXPECT_NEAR(y[1] - y[0], dx, 0.2 * dx);
  for (std::size_t i = 1; i + 1 < y.size(); ++i) EXPECT_GT(y[i + 1] - y[i], y[i] - y[i - 1]);

  // x stays uniform.
  EXPECT_EQ(levels(graded, 0).size(), levels(uniform, 0).size());

  // dx_max caps the growth.
  MeshOptions capped = options(dx, true, ratio);
  capped.dx_max = 3.0 * dx;
  const Mesh c = generateMesh(g, capped);
  for (int axis : {1, 2}) {
    const std::vector<double> v = levels(c, axis);
    for (std::size_t i = 0; i + 1 < v.size(); ++i) EXPECT_LT(v[i + 1] - v[i], 3.3 * dx);
  }

  // uniform_y grades z only: y keeps the uniform mesh's levels, z the graded one's.
  MeshOptions zonly = options(dx, true, ratio);
  zonly.uniform_y = true;
  const Mesh zg = generateMesh(g, zonly);
  EXPECT_EQ(levels(zg, 1), levels(uniform, 1));
  EXPECT_EQ(levels(zg, 2), levels(graded, 2));
}

// gmsh is not thread-safe: concurrent callers are serialised, and each gets its mesh.
TEST(Generator, ConcurrentCallsGiveTheSameMesh) {
  const GrooveDesign g = design(2, 0.3, 0.37, 0.9);
  const MeshOptions o = options(1.0 / 16.0);
  const Mesh reference = generateMesh(g, o);
  std::vector<Mesh> meshes(4);
  std::vector<std::thread> threads;
  for (Mesh& m : meshes) threads.emplace_back([&] { m = generateMesh(g, o); });
  for (std::thread& t : threads) t.join();
  for (const Mesh& m : meshes) {
    EXPECT_TRUE(m.nodes == reference.nodes);
    EXPECT_TRUE(m.tets == reference.tets);
  }
}

// gmsh sets OpenMP's thread count to its option's (1) when it starts and meshes;
// the caller's must come back, or every solver loop after a mesh runs on one thread.
TEST(Generator, MeshingKeepsTheCallersThreadCount) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(3);
  const Mesh m = generateMesh(design(1, 0.5, 0.5), options(0.25));
  EXPECT_GT(m.tets.rows(), 0);
  EXPECT_EQ(omp_get_max_threads(), 3);
  omp_set_num_threads(saved);
}

TEST(MeshStatsTest, RadiusRatioOfKnownTets) {
  const double a[3] = {1, 1, 1}, b[3] = {1, -1, -1}, c[3] = {-1, 1, -1}, d[3] = {-1, -1, 1};
  EXPECT_NEAR(radiusRatio(a, b, c, d), 1.0, 1e-12);  // regular
  const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  // r_in = 1 / (3 + sqrt 3), r_circ = sqrt(3) / 2.
  EXPECT_NEAR(radiusRatio(o, x, y, z), 3.0 * (1.0 / (3.0 + std::sqrt(3.0))) / (std::sqrt(3.0) / 2.0), 1e-12);
  const double flat[3] = {0.5, 0.5, 0.0};
  EXPECT_EQ(radiusRatio(o, x, y, flat), 0.0);
}

}  // namespace
}  // namespace groove
