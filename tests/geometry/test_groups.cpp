// Physical groups, face by face: the groups partition the boundary of the tet mesh,
// every triangle faces outward, and its group is the one its place and normal imply.
#include <gtest/gtest.h>

#include "groove/geometry/generator.hpp"
#include "mesh_checks.hpp"

namespace groove {
namespace {

using test::Tri;
using test::V3;

// The group a boundary triangle must be in, from its centroid c and unit outward
// normal n alone (DESIGN.md section 1).
std::string expectedGroup(const GrooveDesign& g, bool half, const V3& c, const V3& n) {
  const double tol = 1e-9;
  auto is = [&](const V3& axis) { return (n - axis).norm() < 1e-9; };
  if (is({0, 0, -1}) && std::abs(c.z()) < tol) return group::contact;
  if (is({0, 0, 1}) && std::abs(c.z() - g.H) < tol) return group::top;
  if (is({0, 0, -1}) && std::abs(c.z() - g.depth) < tol) return group::groove;  // floor
  if (is({0, -1, 0}) && std::abs(c.y()) < tol) return c.z() > 0.5 * g.H ? group::plate : group::free;
  if (is({0, 1, 0}) && std::abs(c.y() - g.L) < tol) return group::free;
  if (is({-1, 0, 0}) && std::abs(c.x()) < tol) return group::free;
  if (is({1, 0, 0}) && std::abs(c.x() - g.W) < tol && !half) return group::free;
  if (is({1, 0, 0}) && std::abs(c.x() - 0.5 * g.W) < tol && half) return group::symmetry;
  if (std::abs(n.x()) > 1.0 - 1e-9 && c.z() < g.depth) return group::groove;  // a pillar wall
  return "none";
}

void checkGroups(const GrooveDesign& g, bool half) {
  SCOPED_TRACE("nx " + std::to_string(g.nx) + " d " + std::to_string(g.depth) + (half ? " half" : " full"));
  MeshOptions o;
  o.dx = 0.1;
  o.half = half;
  const Mesh m = generateMesh(g, o);
  const std::map<Tri, Tri> boundary = test::boundaryFaces(m);

  std::map<Tri, int> seen;
  for (const auto& [name, tris] : m.faces) {
    for (int r = 0; r < tris.rows(); ++r) {
      const Tri t = test::row(tris, r);
      ++seen[test::sorted(t)];
      const auto b = boundary.find(test::sorted(t));
      ASSERT_NE(b, boundary.end()) << name << " triangle " << r << " is not on the boundary";
      const V3 n = test::normal(m, t);
      EXPECT_GT(n.dot(test::normal(m, b->second)), 0.0) << name << " triangle " << r << " faces inward";
      EXPECT_EQ(expectedGroup(g, half, test::centroid(m, t), n.normalized()), name)
          << "triangle " << r << " at " << test::centroid(m, t).transpose();
    }
  }
  EXPECT_EQ(seen.size(), boundary.size()) << "boundary triangles missing from the groups";
  for (const auto& [key, count] : seen) EXPECT_EQ(count, 1) << "a triangle in two groups";
  EXPECT_EQ(m.faces.count(group::symmetry), half ? 1u : 0u);

  // Areas from the design.
  const double part = half ? 0.5 : 1.0;
  const double section = g.W * g.H - g.phi * g.W * g.depth;         // cross-section
  const double below = 0.5 * g.W * g.H - g.phi * g.W * std::min(g.depth, 0.5 * g.H);
  const double plate = section - below;
  const double groove = g.L * (g.phi * g.W + 2.0 * g.nx * g.depth);  // floors + walls
  const double sides = 2.0 * (g.H - g.depth) * g.L;                   // x = 0, W above d
  const double tol = 1e-12;
  EXPECT_NEAR(test::area(m, m.faces.at(group::top)), part * g.L * g.W, tol);
  EXPECT_NEAR(test::area(m, m.faces.at(group::plate)), part * plate, tol);
  EXPECT_NEAR(test::area(m, m.faces.at(group::free)), part * (sides + below + section), tol);
  if (half) {
    // The middle of the block is a pillar centre for odd nx, a groove centre for even.
    const double h = g.nx % 2 ? g.H : g.H - g.depth;
    EXPECT_NEAR(test::area(m, m.faces.at(group::symmetry)), h * g.L, tol);
    EXPECT_NEAR(test::area(m, m.faces.at(group::groove)),
                0.5 * g.L * g.phi * g.W + g.L * g.depth * 2.0 * (g.nx / 2) + (g.nx % 2 ? g.L * g.depth : 0.0), tol);
  } else {
    EXPECT_NEAR(test::area(m, m.faces.at(group::groove)), groove, tol);
  }
}

GrooveDesign small(int nx, double phi, double depth) {
  GrooveDesign g;
  g.L = 0.6;
  g.nx = nx;
  g.phi = phi;
  g.depth = depth;
  return g;
}

TEST(PhysicalGroups, EveryBoundaryTriangleIsInItsGroup) {
  for (bool half : {false, true}) {
    checkGroups(small(2, 0.4, 0.3), half);   // groove floor below the plate edge
    checkGroups(small(3, 0.35, 0.7), half);  // above it; odd nx cuts the middle pillar
    checkGroups(small(1, 0.5, 0.5), half);   // floor on the plate edge
  }
}

TEST(PhysicalGroups, FlatBlockHasNoGrooveFaces) {
  for (bool half : {false, true}) {
    GrooveDesign g = small(3, 0.0, 0.0);
    MeshOptions o;
    o.dx = 0.1;
    o.half = half;
    const Mesh m = generateMesh(g, o);
    EXPECT_EQ(m.faces.at(group::groove).rows(), 0);
    EXPECT_NEAR(test::area(m, m.faces.at(group::contact)), (half ? 0.5 : 1.0) * g.L * g.W, 1e-12);
    EXPECT_EQ(test::components(m.faces.at(group::contact)), 1);
  }
}

}  // namespace
}  // namespace groove
