#include "spacing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace groove::detail {

namespace {
// The integral of 1/h is tabulated on a sub-grid with a fixed number of intervals,
// scaled with the segment, so that positions move continuously with a and b.
constexpr int kSubIntervals = 16384;

std::vector<double> cumulative(double a, double b, const SizeField& h) {
  std::vector<double> cum(kSubIntervals + 1, 0.0);
  const double ds = (b - a) / kSubIntervals;
  double prev = 1.0 / h(a);
  for (int k = 1; k <= kSubIntervals; ++k) {
    const double cur = 1.0 / h(a + k * ds);
    cum[k] = cum[k - 1] + 0.5 * (prev + cur) * ds;
    prev = cur;
  }
  return cum;
}
}  // namespace

double SizeField::operator()(double s) const {
  double h = dx;
  if (!uniform()) {
    h = std::numeric_limits<double>::infinity();
    for (double f : fine) h = std::min(h, dx + (grading - 1.0) * std::abs(s - f));
  }
  return dx_max > 0.0 ? std::min(h, dx_max) : h;
}

long long cellCount(double a, double b, const SizeField& h, int min_cells) {
  const double cells = h.uniform() ? (b - a) / h.dx : cumulative(a, b, h).back();
  // Clamped so that an absurd dx still gives a count (rejected later), not overflow.
  return std::max<long long>(min_cells, std::llround(std::min(cells, 1e12)));
}

std::vector<double> nodePositions(double a, double b, const SizeField& h, long long n) {
  std::vector<double> z(n + 1);
  z.front() = a;
  z.back() = b;
  if (h.uniform()) {
    for (long long i = 1; i < n; ++i) z[i] = a + (b - a) * static_cast<double>(i) / n;
    return z;
  }
  const std::vector<double> cum = cumulative(a, b, h);
  const double ds = (b - a) / kSubIntervals;
  int k = 0;
  for (long long i = 1; i < n; ++i) {
    const double target = cum.back() * static_cast<double>(i) / n;
    while (k + 1 < kSubIntervals && cum[k + 1] < target) ++k;
    const double t = (target - cum[k]) / (cum[k + 1] - cum[k]);
    z[i] = a + (k + t) * ds;
  }
  return z;
}

}  // namespace groove::detail
