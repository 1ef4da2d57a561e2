// Meshing validation: every bad input names its parameter and range, and nothing is
// meshed.
#include <gtest/gtest.h>

#include "groove/core/parameter.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/geometry/msh_io.hpp"

namespace groove {
namespace {

// The parameter a call complains about, or "" when it accepts the input.
template <class F>
std::string rejected(F&& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.parameter();
  }
  return "";
}

std::string rejects(GrooveDesign g, MeshOptions o) { return rejected([&] { validate(g, o); }); }

TEST(MeshValidation, AcceptsThePaperDesignAndTheFlatBlock) {
  EXPECT_EQ(rejects(GrooveDesign{}, MeshOptions{}), "");
  GrooveDesign flat;
  flat.phi = 0.0;
  flat.depth = 0.0;
  EXPECT_EQ(rejects(flat, MeshOptions{}), "");
}

TEST(MeshValidation, NamesTheBadDesignParameter) {
  auto with = [](auto set) {
    GrooveDesign g;
    set(g);
    return rejects(g, MeshOptions{});
  };
  EXPECT_EQ(with([](GrooveDesign& g) { g.phi = 1.0; }), "phi");
  EXPECT_EQ(with([](GrooveDesign& g) { g.phi = -0.1; }), "phi");
  EXPECT_EQ(with([](GrooveDesign& g) { g.nx = 0; }), "nx");
  EXPECT_EQ(with([](GrooveDesign& g) { g.depth = 1.0; }), "depth");  // d = H
  EXPECT_EQ(with([](GrooveDesign& g) { g.depth = 1.5; }), "depth");
  EXPECT_EQ(with([](GrooveDesign& g) { g.depth = 0.0; }), "depth");  // grooves need d > 0
  EXPECT_EQ(with([](GrooveDesign& g) { g.L = -1.0; }), "L");
}

TEST(MeshValidation, PillarsMustBeTwoCellsWide) {
  GrooveDesign g;  // W/nx = 1/3
  MeshOptions o;
  o.dx = 1.0 / 24.0;
  g.phi = 1.0 - 3.0 * 2.0 / 24.0;  // pillar exactly 2 dx: fine
  EXPECT_EQ(rejects(g, o), "");
  g.phi += 1e-3;
  EXPECT_EQ(rejects(g, o), "groove-width");
  g.phi = 0.5;
  g.nx = 30;  // W/nx = 1/30 < 2 dx whatever the grooves
  EXPECT_EQ(rejects(g, o), "groove-width");
  g.phi = 0.0;  // no pillars on a flat block
  EXPECT_EQ(rejects(g, o), "");
}

TEST(MeshValidation, NamesTheBadMeshOption) {
  auto with = [](auto set) {
    MeshOptions o;
    set(o);
    return rejects(GrooveDesign{}, o);
  };
  EXPECT_EQ(with([](MeshOptions& o) { o.dx = -0.1; }), "dx");
  EXPECT_EQ(with([](MeshOptions& o) { o.dx = 0.0; }), "dx");
  EXPECT_EQ(with([](MeshOptions& o) { o.dx = 0.6; }), "dx");  // > H/2
  EXPECT_EQ(with([](MeshOptions& o) { o.dx = std::nan(""); }), "dx");
  EXPECT_EQ(with([](MeshOptions& o) { o.dx = 1e-3; }), "dx");  // ~1e10 tets: over max_tets
  EXPECT_EQ(with([](MeshOptions& o) { o.dx = 1e-300; }), "dx");  // no overflow either
  EXPECT_EQ(with([](MeshOptions& o) { o.dx = 1e-300; o.grading = 1.2; }), "dx");
  EXPECT_EQ(with([](MeshOptions& o) { o.grading = 0.9; }), "grading");
  EXPECT_EQ(with([](MeshOptions& o) { o.grading = 2.0; }), "grading");
  EXPECT_EQ(with([](MeshOptions& o) { o.dx_max = 0.5 * o.dx; }), "dx-max");
  EXPECT_EQ(with([](MeshOptions& o) { o.grading = 1.5; o.dx_max = 0.1; }), "");
}

TEST(MeshValidation, MessageGivesTheAllowedRange) {
  MeshOptions o;
  o.grading = 3.0;
  try {
    validate(GrooveDesign{}, o);
    FAIL() << "grading = 3 accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("1 <= grading <= 1.5"), std::string::npos) << e.what();
  }
}

TEST(MeshValidation, GenerateMeshValidatesFirst) {
  GrooveDesign g;
  g.phi = 1.2;
  EXPECT_EQ(rejected([&] { generateMesh(g, MeshOptions{}); }), "phi");
  MeshOptions o;
  o.dx = -1.0;
  EXPECT_EQ(rejected([&] { generateMesh(GrooveDesign{}, o); }), "dx");
}

TEST(MeshValidation, MshVersionParses) {
  EXPECT_EQ(parseMshVersion("4.1"), MshVersion::v4_1);
  EXPECT_EQ(parseMshVersion("2.2"), MshVersion::v2_2);
  EXPECT_EQ(rejected([] { parseMshVersion("3"); }), "msh-version");
}

}  // namespace
}  // namespace groove
