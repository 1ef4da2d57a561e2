#include "groove/core/design.hpp"

#include <limits>

#include "groove/core/parameter.hpp"

namespace groove {

GrooveDesign GrooveDesign::fromGrooveWidth(double L, double W, double H, int nx,
                                           double groove_width, double depth) {
  GrooveDesign g;
  g.L = L;
  g.W = W;
  g.H = H;
  g.nx = nx;
  g.depth = depth;
  require("nx", nx >= 1 && nx <= kMaxPillars,
          "must be an integer in [1, " + std::to_string(kMaxPillars) + "] (got " + std::to_string(nx) + ")");
  require("W", W, positive());
  require("groove-width", groove_width, halfOpen(0.0, W / nx));
  g.phi = groove_width * nx / W;
  return g;
}

void GrooveDesign::validate() const {
  require("L", L, positive());
  require("W", W, positive());
  require("H", H, positive());
  require("nx", nx >= 1 && nx <= kMaxPillars,
          "must be an integer in [1, " + std::to_string(kMaxPillars) + "] (got " + std::to_string(nx) + ")");
  require("phi", phi, halfOpen(0.0, 1.0));
  require("depth", depth, closedInterval(0.0, H));
}

}  // namespace groove
