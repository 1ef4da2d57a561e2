#pragma once
// Layout: where the structured mesh of the half block puts its node planes. The
// cross-section (x in [0, W/2], z in [0, H]) is cut into segments at the pillar walls
// and at z = d, z = H/2; y is one segment [0, L]. Each segment gets its cell count
// from the size field; node positions are computed only when gmsh needs them.
#include <vector>

#include "groove/core/design.hpp"
#include "groove/geometry/generator.hpp"
#include "spacing.hpp"

namespace groove::detail {

struct Axis {
  std::vector<double> breaks;    ///< segment ends, ascending
  std::vector<long long> cells;  ///< cells per segment
  SizeField size;

  int segments() const { return static_cast<int>(cells.size()); }
  long long totalCells() const;
  /// Node positions of segment s, ends included.
  std::vector<double> nodes(int s) const;
};

struct Layout {
  Axis x;                    ///< 0, pillar walls, W/2 (uniform cells)
  Axis z;                    ///< 0, d, H/2, H (graded toward z = 0 and z = H/2)
  Axis y;                    ///< 0, L (graded toward y = 0)
  std::vector<char> pillar;  ///< per x segment: solid below z = d
  int z_d = 0;               ///< index in z.breaks of the groove floor (0 when flat)

  /// Hexahedral cells of the half model; each becomes 6 tetrahedra. A double: for
  /// a tiny dx this is a size estimate that must not overflow.
  double cells() const;
};

/// The layout of a design that validate(design, options) accepts, apart from the
/// mesh size (which is checked from these counts).
Layout makeLayout(const GrooveDesign& design, const MeshOptions& options);

}  // namespace groove::detail
