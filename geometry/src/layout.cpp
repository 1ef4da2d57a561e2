#include "layout.hpp"

#include <algorithm>
#include <cmath>

namespace groove::detail {

long long Axis::totalCells() const {
  long long n = 0;
  for (long long c : cells) n += c;
  return n;
}

std::vector<double> Axis::nodes(int s) const {
  return nodePositions(breaks[s], breaks[s + 1], size, cells[s]);
}

double Layout::cells() const {
  double cross = 0.0;  // cells of the cross-section
  for (int j = 0; j < z.segments(); ++j)
    for (int i = 0; i < x.segments(); ++i)
      if (j >= z_d || pillar[i]) cross += static_cast<double>(x.cells[i]) * z.cells[j];
  return cross * static_cast<double>(y.totalCells());
}

namespace {
void countCells(Axis& a) {
  a.cells.clear();
  for (std::size_t s = 0; s + 1 < a.breaks.size(); ++s)
    a.cells.push_back(cellCount(a.breaks[s], a.breaks[s + 1], a.size));
}
}  // namespace

Layout makeLayout(const GrooveDesign& g, const MeshOptions& o) {
  Layout lay;
  const bool grooved = g.phi > 0.0;
  const double half_w = 0.5 * g.W;

  // x: pillar walls left of W/2, then W/2 itself (a node plane in the full mesh too,
  // so that the full mesh is the mirrored half). The walls never fall on W/2: that is
  // a pillar centre (odd n_x) or a groove centre (even n_x).
  lay.x.breaks.push_back(0.0);
  if (grooved) {
    for (int i = 0; i < g.nx; ++i) {
      for (double wall : {g.pillarCentre(i) - 0.5 * g.pillarWidth(),
                          g.pillarCentre(i) + 0.5 * g.pillarWidth()})
        if (wall < half_w) lay.x.breaks.push_back(wall);
    }
  }
  lay.x.breaks.push_back(half_w);
  for (std::size_t s = 0; s + 1 < lay.x.breaks.size(); ++s) {
    const double mid = 0.5 * (lay.x.breaks[s] + lay.x.breaks[s + 1]);
    const double offset = std::fmod(mid, g.pitch()) - 0.5 * g.pitch();  // from a centre
    lay.pillar.push_back(!grooved || std::abs(offset) < 0.5 * g.pillarWidth());
  }
  lay.x.size = SizeField{o.dx, 1.0, 0.0, {}};

  // z: the plate edge H/2 always; d only with grooves. A depth within a hair of H/2
  // is H/2 (no sliver layer); validate() keeps d itself away from 0 and H.
  const double plate = 0.5 * g.H;
  double d = g.depth;
  if (grooved && std::abs(d - plate) < 1e-6 * o.dx) d = plate;
  lay.z.breaks = {0.0, plate, g.H};
  if (grooved && d != plate) lay.z.breaks.push_back(d);
  std::sort(lay.z.breaks.begin(), lay.z.breaks.end());
  lay.z_d = grooved ? static_cast<int>(std::find(lay.z.breaks.begin(), lay.z.breaks.end(), d) -
                                       lay.z.breaks.begin())
                    : 0;
  lay.z.size = SizeField{o.dx, o.grading, o.dx_max, {0.0, plate}};

  lay.y.breaks = {0.0, g.L};
  lay.y.size = SizeField{o.dx, o.uniform_y ? 1.0 : o.grading, o.dx_max, {0.0}};

  countCells(lay.x);
  countCells(lay.z);
  countCells(lay.y);
  return lay;
}

}  // namespace groove::detail
