// A block mesh from a file: the design it fixes is the generated design, for full and
// half meshes, flat and grooved; a mesh without a required group, with a face off its
// plane or without the 'volume' group is refused naming it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "groove/core/parameter.hpp"
#include "groove/geometry/block_mesh.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/geometry/msh_io.hpp"

namespace groove {
namespace {

namespace fs = std::filesystem;

GrooveDesign design(int nx, double phi, double depth, double L = 1.5) {
  GrooveDesign g;
  g.L = L;
  g.nx = nx;
  g.phi = phi;
  g.depth = depth;
  return g;
}

Mesh mesh(const GrooveDesign& g, bool half, double dx = 1.0 / 12) {
  MeshOptions o;
  o.dx = dx;
  o.half = half;
  return generateMesh(g, o);
}

// The ParameterError message of checkBlockMesh, "" when it passes.
std::string refusal(const Mesh& m) {
  try {
    checkBlockMesh(m, "m.msh");
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "mesh");
    return e.what();
  }
  return "";
}

TEST(BlockMesh, MeasuresTheDesignItWasGeneratedFrom) {
  // Odd and even n_x (a half mesh cuts the centre pillar or the centre groove), flat.
  for (const GrooveDesign& g : {design(3, 0.5, 0.5), design(2, 0.5, 0.25), design(1, 0.3, 0.75),
                                design(3, 0.0, 0.5)})
    for (bool half : {false, true}) {
      SCOPED_TRACE("nx " + std::to_string(g.nx) + " phi " + std::to_string(g.phi) + (half ? " half" : " full"));
      const Mesh m = mesh(g, half);
      EXPECT_EQ(refusal(m), "");
      const GrooveDesign r = measureDesign(m);
      // Coordinates and areas are exact up to round-off: 1e-12 of the block.
      EXPECT_NEAR(r.L, g.L, 1e-12);
      EXPECT_NEAR(r.W, g.W, 1e-12);
      EXPECT_NEAR(r.H, g.H, 1e-12);
      EXPECT_NEAR(r.phi, g.phi, 1e-12);
      EXPECT_EQ(r.nx, g.phi > 0 ? g.nx : 1);
      EXPECT_NEAR(r.depth, g.phi > 0 ? g.depth : 0.0, 1e-12);
    }
}

TEST(BlockMesh, RefusesAMissingGroupNamingIt) {
  for (const char* name : {group::contact, group::top, group::plate}) {
    Mesh m = mesh(design(1, 0.5, 0.5), true, 0.25);
    m.faces.erase(name);
    EXPECT_NE(refusal(m).find(std::string("'") + name + "'"), std::string::npos) << refusal(m);
  }
}

TEST(BlockMesh, RefusesAGroupOffItsPlaneNamingIt) {
  const Mesh base = mesh(design(1, 0.5, 0.5), true, 0.25);
  auto moved = [&](const char* name, int axis, double by) {
    Mesh m = base;
    m.nodes(m.faces.at(name)(0, 0), axis) += by;
    return refusal(m);
  };
  // A contact node lifted off the substrate by 1e-3 H: far above round-off.
  const std::string contact = moved(group::contact, 2, 1e-3);
  EXPECT_NE(contact.find("'contact'"), std::string::npos) << contact;
  EXPECT_NE(contact.find("z = 0"), std::string::npos) << contact;
  EXPECT_NE(moved(group::top, 2, -1e-3).find("'top'"), std::string::npos);
  EXPECT_NE(moved(group::plate, 1, 1e-3).find("'plate'"), std::string::npos);
  EXPECT_NE(moved(group::symmetry, 0, -1e-3).find("'symmetry'"), std::string::npos);
  // A block moved off the origin.
  Mesh shifted = base;
  shifted.nodes.col(0).array() += 0.1;
  EXPECT_NE(refusal(shifted).find("origin"), std::string::npos) << refusal(shifted);
}

TEST(BlockMesh, AFileWithoutTheVolumeGroupIsRefusedNamingIt) {
  const fs::path dir = fs::temp_directory_path() / ("groove-block-mesh-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path good = dir / "good.msh", bad = dir / "bad.msh";
  writeMsh(mesh(design(1, 0.5, 0.5), true, 0.25), good.string(), MshVersion::v2_2);
  EXPECT_NO_THROW(readBlockMesh(good.string()));
  std::stringstream text;
  text << std::ifstream(good).rdbuf();
  std::string s = text.str();
  const std::size_t at = s.find("\"volume\"");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 8, "\"block\"");
  std::ofstream(bad) << s;
  try {
    readBlockMesh(bad.string());
    ADD_FAILURE() << "accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "mesh");
    EXPECT_NE(std::string(e.what()).find("'volume'"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace groove
