#include "gmsh_mesh.hpp"

#include <gmsh.h>

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "groove/core/parameter.hpp"
#include "mesh_ops.hpp"

namespace groove::detail {

namespace {
constexpr int kTriangle = 2;     // gmsh element types
constexpr int kTetrahedron = 4;

// gmsh node tag -> 0-based index: a dense table when the tags are (as gmsh makes
// them) nearly contiguous, a hash map for sparse tags read from foreign files.
class TagIndex {
 public:
  TagIndex(const std::vector<std::size_t>& tags) {
    const std::size_t max_tag = tags.empty() ? 0 : *std::max_element(tags.begin(), tags.end());
    dense_ = max_tag <= 4 * tags.size() + 1024;
    if (dense_) table_.assign(max_tag + 1, -1);
    for (std::size_t i = 0; i < tags.size(); ++i) {
      if (dense_) table_[tags[i]] = static_cast<int>(i);
      else map_[tags[i]] = static_cast<int>(i);
    }
  }
  int operator()(std::size_t tag) const {
    if (dense_) return tag < table_.size() ? table_[tag] : -1;
    const auto it = map_.find(tag);
    return it == map_.end() ? -1 : it->second;
  }

 private:
  bool dense_ = true;
  std::vector<int> table_;
  std::unordered_map<std::size_t, int> map_;
};

[[noreturn]] void badMesh(const std::string& why) { throw ParameterError("mesh", "mesh: " + why); }
}  // namespace

Mesh extractMesh() {
  std::vector<int> types;
  gmsh::model::mesh::getElementTypes(types, 3);
  for (int t : types)
    if (t != kTetrahedron) badMesh("only linear tetrahedra are supported (found gmsh element type " + std::to_string(t) + ")");

  std::vector<std::size_t> node_tags, elem_tags, elem_nodes;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, false, false);
  gmsh::model::mesh::getElementsByType(kTetrahedron, elem_tags, elem_nodes);
  if (elem_tags.empty()) badMesh("no tetrahedra");
  const TagIndex gmsh_index(node_tags);

  // Keep the nodes the tets use, in the order of their tags: the order in which gmsh
  // made them, and the file order after writeMsh (gmsh reorders MSH 2 files by entity).
  std::vector<int> index(node_tags.size(), -1);
  for (std::size_t tag : elem_nodes) {
    const int i = gmsh_index(tag);
    if (i < 0) badMesh("a tetrahedron refers to a missing node");
    index[i] = 0;
  }
  std::vector<int> by_tag(node_tags.size());
  std::iota(by_tag.begin(), by_tag.end(), 0);
  std::sort(by_tag.begin(), by_tag.end(), [&](int a, int b) { return node_tags[a] < node_tags[b]; });
  int n = 0;
  for (int i : by_tag)
    if (index[i] == 0) index[i] = n++;

  Mesh mesh;
  mesh.nodes.resize(n, 3);
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    if (index[i] >= 0)
      for (int k = 0; k < 3; ++k) mesh.nodes(index[i], k) = coord[3 * i + k];

  const long t = static_cast<long>(elem_tags.size());
  mesh.tets.resize(t, 4);
#pragma omp parallel for schedule(static)
  for (long e = 0; e < t; ++e)
    for (int k = 0; k < 4; ++k) mesh.tets(e, k) = index[gmsh_index(elem_nodes[4 * e + k])];
  orientTets(mesh.nodes, mesh.tets);

  for (const char* name : {group::contact, group::groove, group::top, group::plate, group::free})
    mesh.faces[name] = TriArray(0, 3);
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 2);
  for (const auto& [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name.empty()) name = group::nameOf(dim, tag);  // unnamed: known by its fixed number
    if (name.empty()) name = std::to_string(tag);
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities);
    std::vector<int> tri;
    for (int entity : entities) {
      // Fresh vectors each call: gmsh 4.8 does not shrink the ones it is given.
      std::vector<std::size_t> tri_tags, tri_nodes;
      gmsh::model::mesh::getElementsByType(kTriangle, tri_tags, tri_nodes, entity);
      for (std::size_t tag_v : tri_nodes) {
        const int i = gmsh_index(tag_v);
        if (i < 0 || index[i] < 0) badMesh("face group '" + name + "' has a node off the tetrahedra");
        tri.push_back(index[i]);
      }
    }
    TriArray& faces = mesh.faces[name];
    const int old = static_cast<int>(faces.rows());
    faces.conservativeResize(old + static_cast<int>(tri.size() / 3), 3);
    for (std::size_t r = 0; r < tri.size() / 3; ++r)
      for (int k = 0; k < 3; ++k) faces(old + r, k) = tri[3 * r + k];
  }
  mesh.half = mesh.faces.count(group::symmetry) && mesh.faces[group::symmetry].rows() > 0;
  try {
    orientFacesOutward(mesh.tets, mesh.faces);
  } catch (const std::runtime_error& e) {
    badMesh(e.what());
  }
  return mesh;
}

void loadMesh(const Mesh& mesh) {
  const int volume = gmsh::model::addDiscreteEntity(3);
  std::vector<std::size_t> node_tags(mesh.numNodes());
  std::iota(node_tags.begin(), node_tags.end(), std::size_t{1});
  const std::vector<double> coord(mesh.nodes.data(), mesh.nodes.data() + mesh.nodes.size());
  gmsh::model::mesh::addNodes(3, volume, node_tags, coord);

  std::size_t next_elem = 1;
  auto add = [&](int entity, int type, const auto& cells) {
    const std::size_t rows = cells.rows(), cols = cells.cols();
    std::vector<std::size_t> tags(rows), nodes(rows * cols);
    std::iota(tags.begin(), tags.end(), next_elem);
    next_elem += rows;
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t k = 0; k < cols; ++k) nodes[r * cols + k] = cells(r, k) + 1;
    gmsh::model::mesh::addElementsByType(entity, type, tags, nodes);
  };
  add(volume, kTetrahedron, mesh.tets);
  gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, {volume}, group::numberOf(group::volume)),
                               group::volume);

  // The groups of mesh.hpp under their fixed numbers first, then any other (a group
  // read from a foreign file) under the next free number.
  for (const bool known : {true, false})
    for (const auto& [name, tris] : mesh.faces) {
      if (tris.rows() == 0 || (group::numberOf(name) > 0) != known) continue;
      const int surface = gmsh::model::addDiscreteEntity(2);
      add(surface, kTriangle, tris);
      const int tag = known ? group::numberOf(name) : -1;
      gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {surface}, tag), name);
    }
}

}  // namespace groove::detail
