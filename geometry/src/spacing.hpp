#pragma once
// Node positions along one axis of the structured mesh. The cell size is dx at the
// fine points (contact face, plate edge) and grows geometrically away from them:
// a progression dx, g dx, g^2 dx, ... is a size growing linearly with distance s,
// h(s) = dx + (g - 1) s, optionally capped at dx_max.
#include <vector>

namespace groove::detail {

struct SizeField {
  double dx = 1.0;
  double grading = 1.0;      ///< g; 1 is uniform
  double dx_max = 0.0;       ///< 0: no cap
  std::vector<double> fine;  ///< positions where cells are dx; none: uniform
  double operator()(double s) const;
  bool uniform() const { return fine.empty() || grading == 1.0; }
};

/// Number of cells on [a, b]: max(min_cells, round(integral of ds / h)).
long long cellCount(double a, double b, const SizeField& h, int min_cells = 1);

/// The n + 1 ascending node positions on [a, b] (ends exact) that split the integral
/// of ds / h into n equal parts. At fixed n they are continuous in a and b.
std::vector<double> nodePositions(double a, double b, const SizeField& h, long long n);

}  // namespace groove::detail
