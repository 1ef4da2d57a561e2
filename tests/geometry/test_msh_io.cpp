// .msh output: written atomically, re-read by gmsh itself with the same counts and
// physical groups, round-tripped into the same Mesh; a bad path leaves nothing behind.
#include <gmsh.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "groove/core/parameter.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/geometry/msh_io.hpp"
#include "mesh_checks.hpp"

namespace groove {
namespace {

namespace fs = std::filesystem;

class MshIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("groove-msh-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static Mesh sample(bool half) {
    GrooveDesign g;
    g.L = 0.5;
    g.nx = 2;
    g.phi = 0.4;
    g.depth = 0.3;
    MeshOptions o;
    o.dx = 0.1;
    o.half = half;
    return generateMesh(g, o);
  }
  fs::path dir_;
};

// What gmsh itself finds in a file: tets, nodes, physical group names.
struct GmshView {
  std::size_t tets = 0, nodes = 0;
  std::set<std::string> groups;
  std::map<std::string, std::pair<int, int>> numbers;  ///< name -> (dim, physical tag)
};
GmshView openWithGmsh(const fs::path& file) {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::open(file.string());
  GmshView v;
  std::vector<std::size_t> tags, nodes;
  gmsh::model::mesh::getElementsByType(4, tags, nodes);
  v.tets = tags.size();
  std::vector<std::size_t> node_tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, false, false);
  v.nodes = node_tags.size();
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  for (const auto& [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    v.groups.insert(name);
    v.numbers[name] = {dim, tag};
  }
  gmsh::finalize();
  return v;
}

// Triangles as a set, each rotated to start at its smallest node: orientation counts,
// the starting node does not.
std::set<test::Tri> triSet(const TriArray& t) {
  std::set<test::Tri> s;
  for (int r = 0; r < t.rows(); ++r) {
    test::Tri tri = test::row(t, r);
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    s.insert(tri);
  }
  return s;
}

TEST_F(MshIo, GmshReadsBothVersionsWithTheGroups) {
  for (bool half : {false, true}) {
    const Mesh m = sample(half);
    std::set<std::string> expected{group::volume};
    for (const auto& [name, tris] : m.faces)
      if (tris.rows() > 0) expected.insert(name);
    EXPECT_EQ(expected.count(group::symmetry), half ? 1u : 0u);
    for (MshVersion v : {MshVersion::v4_1, MshVersion::v2_2}) {
      const fs::path file = dir_ / (v == MshVersion::v4_1 ? "m41.msh" : "m22.msh");
      writeMsh(m, file.string(), v);
      std::ifstream in(file);
      std::string line;
      std::getline(in, line);
      std::getline(in, line);
      EXPECT_EQ(line.substr(0, 3), v == MshVersion::v4_1 ? "4.1" : "2.2");

      const GmshView view = openWithGmsh(file);
      EXPECT_EQ(view.tets, static_cast<std::size_t>(m.numTets()));
      EXPECT_EQ(view.nodes, static_cast<std::size_t>(m.numNodes()));
      EXPECT_EQ(view.groups, expected);

      // Read back: the same mesh, node for node.
      const Mesh r = readMsh(file.string());
      ASSERT_EQ(r.numNodes(), m.numNodes());
      EXPECT_LT((r.nodes - m.nodes).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_TRUE(r.tets == m.tets);
      EXPECT_EQ(r.half, half);
      for (const auto& [name, tris] : m.faces) EXPECT_EQ(triSet(r.faces.at(name)), triSet(tris)) << name;
    }
    EXPECT_EQ(listing(), (std::vector<std::string>{"m22.msh", "m41.msh"})) << "temporary files left";
  }
}

// The physical numbers of docs/meshes.md, whatever the mesh: full or half (the half has
// a symmetry group more), flat (no groove group) or grooved, either file version.
TEST_F(MshIo, PhysicalGroupNumbersAreFixed) {
  const std::map<std::string, std::pair<int, int>> fixed = {
      {"volume", {3, 1}}, {"contact", {2, 1}}, {"top", {2, 2}}, {"plate", {2, 3}},
      {"symmetry", {2, 4}}, {"groove", {2, 5}}, {"free", {2, 6}}};
  for (double phi : {0.0, 0.4})
    for (bool half : {false, true})
      for (MshVersion v : {MshVersion::v4_1, MshVersion::v2_2}) {
        GrooveDesign g;
        g.L = 0.5;
        g.nx = 2;
        g.phi = phi;
        g.depth = 0.3;
        MeshOptions o;
        o.dx = 0.1;
        o.half = half;
        const fs::path file = dir_ / "m.msh";
        writeMsh(generateMesh(g, o), file.string(), v);
        const GmshView view = openWithGmsh(file);
        SCOPED_TRACE(std::string(half ? "half" : "full") + (phi > 0 ? " grooved" : " flat"));
        EXPECT_EQ(view.groups.count("symmetry"), half ? 1u : 0u);
        EXPECT_EQ(view.groups.count("groove"), phi > 0 ? 1u : 0u);
        for (const auto& [name, number] : view.numbers) {
          ASSERT_TRUE(fixed.count(name)) << name;
          EXPECT_EQ(number, fixed.at(name)) << name;
          EXPECT_EQ(group::numberOf(name), number.second) << name;
        }
      }
}

TEST_F(MshIo, OverwritesAnExistingFile) {
  const fs::path file = dir_ / "m.msh";
  std::ofstream(file) << "old";
  writeMsh(sample(true), file.string());
  EXPECT_GT(fs::file_size(file), 1000u);
  EXPECT_EQ(listing(), std::vector<std::string>{"m.msh"});
}

TEST_F(MshIo, UnwritablePathThrowsAndLeavesNothing) {
  const Mesh m = sample(true);
  std::ofstream(dir_ / "file.txt") << "x";
  fs::create_directory(dir_ / "sub.msh");
  for (const fs::path& bad : {dir_ / "missing" / "m.msh", dir_ / "file.txt" / "m.msh", dir_ / "sub.msh",
                             dir_ / "m.vtk", fs::path("/proc/groove-test.msh")}) {
    SCOPED_TRACE(bad.string());
    try {
      writeMsh(m, bad.string());
      ADD_FAILURE() << "accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.parameter(), "out");
    }
    EXPECT_THROW(checkOutputPath(bad.string()), ParameterError);
  }
  EXPECT_EQ(listing(), (std::vector<std::string>{"file.txt", "sub.msh"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "sub.msh"));
  EXPECT_FALSE(fs::exists("/proc/groove-test.msh"));
}

TEST_F(MshIo, ReadingAMissingFileNamesTheMesh) {
  try {
    readMsh((dir_ / "none.msh").string());
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "mesh");
  }
}

}  // namespace
}  // namespace groove
