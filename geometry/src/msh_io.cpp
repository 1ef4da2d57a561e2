#include "groove/geometry/msh_io.hpp"

#include <gmsh.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <system_error>

#include "gmsh_mesh.hpp"
#include "gmsh_session.hpp"
#include "groove/core/parameter.hpp"

namespace groove {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void badOut(const std::string& path, const std::string& why) {
  throw ParameterError("out", "parameter 'out' = '" + path + "': " + why);
}

// A name no other writer uses, next to the target so that rename() is atomic; gmsh
// picks the format from the extension, so it ends in .msh too.
fs::path temporaryName(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".msh";
  return target.parent_path() / name;
}
// A 3D physical group named "volume", or unnamed with its fixed number.
bool hasVolumeGroup() {
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 3);
  for (const auto& [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name == group::volume || (name.empty() && group::nameOf(dim, tag) == group::volume)) return true;
  }
  return false;
}
}  // namespace

MshVersion parseMshVersion(const std::string& text) {
  if (text == "4.1" || text == "4") return MshVersion::v4_1;
  if (text == "2.2" || text == "2") return MshVersion::v2_2;
  throw ParameterError("msh-version", "parameter 'msh-version' = '" + text + "'; allowed: 4.1, 2.2");
}

void checkOutputPath(const std::string& path) {
  const fs::path p(path);
  if (p.extension() != ".msh") badOut(path, "must end in .msh");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) badOut(path, "directory '" + dir.string() + "' does not exist");
  if (fs::is_directory(p, ec)) badOut(path, "is a directory");
  // Permission bits do not tell (root, read-only mounts, /proc): try a probe file.
  const fs::path probe = temporaryName(dir / p.filename());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) badOut(path, "directory '" + dir.string() + "' is not writable");
  ::close(fd);
  fs::remove(probe, ec);
}

void writeMsh(const Mesh& mesh, const std::string& path, MshVersion version) {
  checkOutputPath(path);
  const fs::path target = fs::path(path).parent_path().empty() ? fs::path(".") / path : fs::path(path);
  const fs::path tmp = temporaryName(target);
  std::error_code ec;
  try {
    detail::GmshSession session;
    gmsh::model::add("groove");
    detail::loadMesh(mesh);
    gmsh::option::setNumber("Mesh.MshFileVersion", version == MshVersion::v4_1 ? 4.1 : 2.2);
    gmsh::option::setNumber("Mesh.Binary", 0);
    gmsh::option::setNumber("Mesh.SaveAll", 0);  // just the physical groups
    gmsh::write(tmp.string());
  } catch (...) {  // gmsh throws non-std exceptions on I/O errors
    fs::remove(tmp, ec);
    badOut(path, "gmsh could not write it");
  }
  if (!fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0) {
    fs::remove(tmp, ec);
    badOut(path, "gmsh could not write it");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    badOut(path, "could not rename the written file into place");
  }
}

Mesh readMsh(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw ParameterError("mesh", "parameter 'mesh' = '" + path + "': no such file");
  detail::GmshSession session;
  try {
    gmsh::open(path);
  } catch (...) {
    throw ParameterError("mesh", "parameter 'mesh' = '" + path + "': gmsh cannot read it");
  }
  if (!hasVolumeGroup())
    throw ParameterError("mesh", "parameter 'mesh' = '" + path + "': no 3D physical group '" +
                                     group::volume + "' (number " +
                                     std::to_string(group::numberOf(group::volume)) + ") holds the tetrahedra");
  try {
    return detail::extractMesh();
  } catch (const ParameterError& e) {
    std::string why = e.what();
    if (why.rfind("mesh: ", 0) == 0) why = why.substr(6);
    throw ParameterError("mesh", "parameter 'mesh' = '" + path + "': " + why);
  }
}

}  // namespace groove
