// simulate --mesh: a mesh of the user's own. The generated mesh's nodes and tetrahedra,
// written by a plain script (tests/app/plain_msh.py: no groove, no gmsh) with groups it
// finds itself, give the generated run's mu_M; an unstructured mesh made by gmsh from
// its CAD kernel runs and has the design it was drawn with; a mesh without a group,
// with the contact face off z = 0 or contradicted by a flag is refused with exit 2.
#include <gmsh.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"
#include "groove/runfile/run_file.hpp"

namespace {

// The half block with one pillar (phi = 0.5, d = H/2) at H/4, two bulk slips.
const std::string kDesign = "--nx 1 --phi 0.5 --depth 0.5";
const std::string kRun = "--cycles 2 --u-max 0.12 --json";

double number(const std::string& file, const char* group, const char* name) {
  const auto a = groove::readAttribute(file, group, name);
  return std::holds_alternative<double>(a) ? std::get<double>(a) : double(std::get<long long>(a));
}

std::string text(const std::string& file, const char* group, const char* name) {
  return std::get<std::string>(groove::readAttribute(file, group, name));
}

class UserMesh : public Cli {
 protected:
  // plain_msh.py's file of a run file's mesh.
  void plainMsh(const std::string& run_file, const std::string& out) {
    const std::string cmd = "cd '" + dir_.string() + "' && /usr/bin/python3 '" GROOVE_SOURCE_DIR
                            "/tests/app/plain_msh.py' " + run_file + " " + out + " --half";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  // `groove mesh` of the test design, its physical names edited by `edit`.
  void editedMsh(const std::string& out, const std::string& from, const std::string& to) {
    ASSERT_EQ(run("mesh " + kDesign + " --dx 0.25 --half --msh-version 2.2 --out g.msh").status, 0);
    std::string s = slurp((dir_ / "g.msh").string());
    fs::remove(dir_ / "g.msh");
    const std::size_t at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    write(out, s);
  }
};

TEST_F(UserMesh, ThePlainlyWrittenGeneratedMeshGivesTheGeneratedMuM) {
  const Result gen = run("simulate " + kDesign + " --dx 0.25 " + kRun + " --out gen.h5");
  ASSERT_EQ(gen.status, 0) << gen.err;
  plainMsh("gen.h5", "plain.msh");
  const Result user = run("simulate --mesh plain.msh " + kRun + " --out user.h5");
  ASSERT_EQ(user.status, 0) << user.err;
  const auto g = nlohmann::json::parse(gen.out), u = nlohmann::json::parse(user.out);
  ASSERT_FALSE(g["mu_M"].is_null());
  EXPECT_EQ(u["nodes"], g["nodes"]);
  EXPECT_EQ(u["tetrahedra"], g["tetrahedra"]);
  EXPECT_TRUE(u["half"].get<bool>());
  // The same nodes in the same order and the same tetrahedra: the same matrices; only the
  // order in which the face triangles are summed differs (round-off, 1e-16), which two
  // bulk slips on this periodic design leave far below 1e-9.
  const double mg = g["mu_M"].get<double>(), mu = u["mu_M"].get<double>();
  EXPECT_NEAR(mu, mg, 1e-9 * mg);
  ASSERT_EQ(u["events"].size(), g["events"].size());
  for (std::size_t i = 0; i < g["events"].size(); ++i)
    EXPECT_NEAR(u["events"][i]["U"].get<double>(), g["events"][i]["U"].get<double>(),
                1e-9 * g["events"][i]["U"].get<double>());
  // The run file records the design the mesh fixes, that it came from a file, and its hash.
  const std::string f = (dir_ / "user.h5").string();
  EXPECT_NEAR(number(f, "/parameters", "phi"), 0.5, 1e-12);
  EXPECT_NEAR(number(f, "/parameters", "depth"), 0.5, 1e-12);
  EXPECT_EQ(number(f, "/parameters", "nx"), 1);
  EXPECT_NEAR(number(f, "/parameters", "L"), 4, 1e-12);
  EXPECT_NEAR(number(f, "/parameters", "W"), 1, 1e-12);
  EXPECT_EQ(number(f, "/parameters", "dx"), 0);
  EXPECT_EQ(text(f, "/parameters", "mesh"), "plain.msh");
  EXPECT_EQ(text(f, "/parameters", "mesh_hash").size(), 16u);
  EXPECT_EQ(text((dir_ / "gen.h5").string(), "/parameters", "mesh_hash"), "");
}

TEST_F(UserMesh, AnUnstructuredGmshMeshOfTheBlockRuns) {
  // tests/app/data/unstructured_block.geo meshed by gmsh itself (Delaunay, size H/4).
  const std::string msh = (dir_ / "u.msh").string();
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::open(GROOVE_SOURCE_DIR "/tests/app/data/unstructured_block.geo");
  gmsh::model::mesh::generate(3);
  gmsh::write(msh);
  gmsh::finalize();
  const std::string first = "--cycles 1 --u-max 0.12 --json";  // to the first bulk slip
  const Result u = run("simulate --mesh u.msh " + first + " --out u.h5");
  ASSERT_EQ(u.status, 0) << u.err;
  const auto j = nlohmann::json::parse(u.out);
  const std::string f = (dir_ / "u.h5").string();
  EXPECT_NEAR(number(f, "/parameters", "phi"), 0.5, 1e-9);
  EXPECT_NEAR(number(f, "/parameters", "depth"), 0.5, 1e-9);
  EXPECT_EQ(number(f, "/parameters", "nx"), 1);
  ASSERT_EQ(j["cycles"].get<int>(), 1) << j["stop_reason"];
  // The same block on the generated (structured) mesh of the same size: two H/4
  // discretisations of one block, whose first peaks differ by their discretisation
  // error (measured: 0.9%; their second peaks 3.1%). 5% allows for it and still
  // catches a wrong F_N (W of a half model not doubled: twice the peak), contact area
  // or group.
  const Result gen = run("simulate " + kDesign + " --dx 0.25 " + first);
  ASSERT_EQ(gen.status, 0) << gen.err;
  const double mg = nlohmann::json::parse(gen.out)["mu_M"].get<double>();
  EXPECT_NEAR(j["mu_M"].get<double>(), mg, 0.05 * mg) << "unstructured " << j["tetrahedra"] << " tets";
  std::printf("unstructured: %d nodes, %d tetrahedra, mu_M %.6f; generated mu_M %.6f\n",
              j["nodes"].get<int>(), j["tetrahedra"].get<int>(), j["mu_M"].get<double>(), mg);
}

TEST_F(UserMesh, TheHashTellsTwoFilesApartAndAGeneratedMeshHasNone) {
  ASSERT_EQ(run("mesh " + kDesign + " --dx 0.25 --half --msh-version 2.2 --out a.msh").status, 0);
  ASSERT_EQ(run("mesh " + kDesign + " --dx 0.25 --half --msh-version 4.1 --out b.msh").status, 0);
  auto hash = [&](const std::string& args) {
    const Result r = run("simulate --check " + args);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out)["mesh_hash"].get<std::string>();
  };
  const std::string a = hash("--mesh a.msh"), b = hash("--mesh b.msh");
  EXPECT_EQ(a.size(), 16u);
  EXPECT_NE(a, b);  // the same mesh in two file versions: two files
  EXPECT_EQ(a, hash("--mesh a.msh"));
  EXPECT_EQ(hash(kDesign), "");
}

struct BadUserMesh {
  const char* name;
  const char* from;  // edit of the written mesh: this text ...
  const char* to;    // ... becomes this ("": no edit)
  const char* args;
  const char* names;  // what the message must mention
};

class RefusedUserMesh : public UserMesh, public ::testing::WithParamInterface<BadUserMesh> {};

TEST_P(RefusedUserMesh, ExitsWithStatus2NamingItAndWritesNothing) {
  const BadUserMesh& c = GetParam();
  if (*c.from) editedMsh("m.msh", c.from, c.to);
  else ASSERT_EQ(run("mesh " + kDesign + " --dx 0.25 --half --out m.msh").status, 0);
  const std::size_t before = files();
  const Result r = run(std::string("simulate --mesh m.msh ") + c.args + " --out out.h5");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
  EXPECT_EQ(files(), before) << "a file was created";
  EXPECT_TRUE(r.out.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, RefusedUserMesh,
    ::testing::Values(
        BadUserMesh{"no_contact", "\"contact\"", "\"bottom\"", "", "'contact'"},
        BadUserMesh{"no_top", "\"top\"", "\"lid\"", "", "'top'"},
        BadUserMesh{"no_plate", "\"plate\"", "\"push\"", "", "'plate'"},
        BadUserMesh{"no_volume", "\"volume\"", "\"block\"", "", "'volume'"},
        // the group named contact is the top face: off z = 0
        BadUserMesh{"contact_off_z0", "2 1 \"contact\"\n2 2 \"top\"", "2 1 \"top\"\n2 2 \"contact\"", "",
                    "'contact' must lie on z = 0"},
        BadUserMesh{"not_a_mesh", "$MeshFormat", "garbage", "", "mesh"},
        BadUserMesh{"length", "", "", "--L 5", "'L'"},
        BadUserMesh{"width", "", "", "--W 2", "'W'"},
        BadUserMesh{"pillars", "", "", "--nx 2", "'nx'"},
        BadUserMesh{"phi", "", "", "--phi 0.3", "'phi'"},
        BadUserMesh{"groove_width", "", "", "--groove-width 0.3", "'groove-width'"},
        BadUserMesh{"depth", "", "", "--depth 0.3", "'depth'"},
        BadUserMesh{"dx", "", "", "--dx 0.1", "'dx'"},
        BadUserMesh{"grading", "", "", "--grading 1.2", "'grading'"},
        BadUserMesh{"full", "", "", "--full", "'full'"},
        BadUserMesh{"error_estimate", "", "", "--error-estimate", "'error-estimate'"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_F(UserMesh, AMissingFileIsRefusedNamingTheMesh) {
  const Result r = run("simulate --mesh none.msh --out out.h5");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("'mesh'"), std::string::npos) << r.err;
  EXPECT_EQ(files(), 0u);
}

TEST_F(UserMesh, FlagsThatAgreeWithTheMeshAreAccepted) {
  ASSERT_EQ(run("mesh " + kDesign + " --dx 0.25 --half --out m.msh").status, 0);
  const Result r = run("simulate --mesh m.msh --check --L 4 --W 1 --H 1 " + kDesign);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mesh"], "m.msh");
  EXPECT_NEAR(j["phi"].get<double>(), 0.5, 1e-12);
}

}  // namespace
