#include "groove/geometry/generator.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "gmsh_mesh.hpp"
#include "gmsh_session.hpp"
#include "groove/core/parameter.hpp"
#include "layout.hpp"
#include "mesh_ops.hpp"

namespace groove {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Segments shorter than this fraction of dx would be slivers that gmsh merges away.
constexpr double kSliver = 1e-6;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace

void validate(const GrooveDesign& g, const MeshOptions& o) {
  g.validate();
  require("dx", o.dx, Range{0.0, 0.5 * g.H, true, false});
  require("grading", o.grading, closedInterval(1.0, 1.5));
  if (o.dx_max != 0.0) require("dx-max", o.dx_max, Range{o.dx, kInf, false, true});
  if (g.phi > 0.0) {
    const double eps = kSliver * o.dx;
    require("depth", g.depth, openInterval(eps, g.H - eps));
    // A pillar needs two cells across; a groove narrower than a sliver cannot be meshed.
    // (A pillar of exactly 2 dx passes despite rounding.)
    const double max_lg = g.pitch() - 2.0 * o.dx + 1e-12 * g.pitch();
    require("groove-width", max_lg >= 2.0 * eps,
            "pillars cannot be 2 dx wide: W/nx = " + fmt(g.pitch()) + " < 2 dx = " + fmt(2.0 * o.dx) +
                " (lower nx or dx)");
    const Range lg = closedInterval(2.0 * eps, max_lg);
    require("groove-width", lg.contains(g.grooveWidth()),
            fmt(g.grooveWidth()) + " (phi = " + fmt(g.phi) + ") is out of range; allowed: " +
                lg.describe("groove-width") + " (phi <= " + fmt(max_lg * g.nx / g.W) +
                "), so that pillars W/nx - groove-width are at least 2 dx wide");
  }
  const double tets = (o.half ? 6.0 : 12.0) * detail::makeLayout(g, o).cells();
  require("dx", tets <= static_cast<double>(o.max_tets),
          fmt(o.dx) + " gives " + fmt(tets) + " tetrahedra, more than the limit of " +
              fmt(static_cast<double>(o.max_tets)) + " (raise dx, or grade the mesh)");
}

namespace {

namespace geo = gmsh::model::geo;

// gmsh layer heights of an extrusion over the nodes of one segment: the fractions of
// its length reached after each layer, starting from the front or the back end.
std::vector<double> layerHeights(const std::vector<double>& nodes, bool from_back) {
  const std::size_t n = nodes.size() - 1;
  const double a = nodes.front(), len = nodes.back() - nodes.front();
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i)
    h[i] = from_back ? (nodes.back() - nodes[n - 1 - i]) / len : (nodes[i + 1] - a) / len;
  h.back() = 1.0;
  return h;
}

// Extrudes `ents` (all of one dimension) by (dx, dy, dz) in the given layers. Returns
// the far-side entities in input order and appends the extruded ones to `bodies`.
std::vector<int> extrude(int dim, const std::vector<int>& ents, double dx, double dy, double dz,
                         const std::vector<double>& heights, std::vector<int>& bodies) {
  gmsh::vectorpair in, out;
  for (int e : ents) in.emplace_back(dim, e);
  geo::extrude(in, dx, dy, dz, out, std::vector<int>(heights.size(), 1), heights);
  std::vector<int> far;
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].first == dim + 1) {
      bodies.push_back(out[i].second);
      far.push_back(out[i - 1].second);
    }
  return far;
}

// The physical group of a boundary surface of the half model, from its bounding box.
const char* classify(const double* lo, const double* hi, const GrooveDesign& g, double tol) {
  auto at = [tol](double v, double target) { return std::abs(v - target) < tol; };
  if (at(lo[1], hi[1])) {  // a cross-section, y = 0 or y = L
    return at(lo[1], 0.0) && lo[2] > 0.5 * g.H - tol ? group::plate : group::free;
  }
  if (at(lo[2], hi[2])) {  // horizontal: bottom, top, or a groove floor
    if (at(lo[2], 0.0)) return group::contact;
    if (at(lo[2], g.H)) return group::top;
    return group::groove;
  }
  if (at(lo[0], 0.0)) return group::free;  // side face x = 0 above the grooves
  if (at(lo[0], 0.5 * g.W)) return group::symmetry;
  return group::groove;  // a pillar wall
}

// Builds the half block in gmsh's built-in kernel, all by extrusion so that every
// node position is ours: points -> x segments at z = d (z = 0 if flat) -> pillars
// downward and the bulk upward -> volumes along y.
void buildHalfModel(const GrooveDesign& g, const detail::Layout& lay) {
  const auto& x = lay.x.breaks;
  const auto& z = lay.z.breaks;
  const double z_d = z[lay.z_d];

  std::vector<int> chain, ignored;
  int point = geo::addPoint(x[0], 0.0, z_d);
  for (int s = 0; s < lay.x.segments(); ++s) {
    std::vector<int> line;
    point = extrude(0, {point}, x[s + 1] - x[s], 0.0, 0.0,
                    layerHeights(lay.x.nodes(s), false), line)[0];
    chain.push_back(line[0]);
  }

  std::vector<int> surfaces, curves;
  for (int s = 0; s < lay.x.segments(); ++s)
    if (lay.pillar[s]) curves.push_back(chain[s]);
  for (int j = lay.z_d - 1; j >= 0; --j)
    curves = extrude(1, curves, 0.0, 0.0, z[j] - z[j + 1], layerHeights(lay.z.nodes(j), true), surfaces);
  curves = chain;
  for (int j = lay.z_d; j < lay.z.segments(); ++j)
    curves = extrude(1, curves, 0.0, 0.0, z[j + 1] - z[j], layerHeights(lay.z.nodes(j), false), surfaces);

  std::vector<int> volumes;
  extrude(2, surfaces, 0.0, g.L, 0.0, layerHeights(lay.y.nodes(0), false), volumes);
  geo::synchronize();

  const double tol = 1e-9 * std::max({g.L, g.W, g.H});
  std::map<std::string, std::vector<int>> groups;
  gmsh::vectorpair all;
  gmsh::model::getEntities(all, 2);
  for (const auto& [dim, tag] : all) {
    std::vector<int> up, down;
    gmsh::model::getAdjacencies(dim, tag, up, down);
    if (up.size() != 1) continue;  // interior
    double lo[3], hi[3];
    gmsh::model::getBoundingBox(dim, tag, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    groups[classify(lo, hi, g, tol)].push_back(tag);
  }
  for (const auto& [name, tags] : groups)
    gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, tags), name);
  gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, volumes), group::volume);
}

}  // namespace

Mesh generateMesh(const GrooveDesign& design, const MeshOptions& options) {
  validate(design, options);
  const detail::Layout layout = detail::makeLayout(design, options);
  Mesh half;
  {
    detail::GmshSession session(options.verbose);
    gmsh::model::add("groove");
    // The extrusions decide every node; keep gmsh from moving or merging any.
    gmsh::option::setNumber("Geometry.Tolerance", 1e-12);
    gmsh::option::setNumber("Mesh.Optimize", 0);
    buildHalfModel(design, layout);
    gmsh::model::mesh::generate(3);
    half = detail::extractMesh();
  }
  half.half = true;
  return options.half ? half : detail::mirrorHalf(half, design.W);
}

}  // namespace groove
