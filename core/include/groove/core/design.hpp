#pragma once
// GrooveDesign: the block and its longitudinal grooves (DESIGN.md section 1).
// Axes: x across the width W, y along the length L (driving), z up (height H).
// n_x pillars of width W/n_x - l_g and height d; pillar i centred at
// x = (i + 1/2) W / n_x, so half-width grooves (l_g/2) sit at both side faces.
#include <string>

namespace groove {

/// Most pillars a design may have (a mesh needs two cells across each).
inline constexpr int kMaxPillars = 256;

struct GrooveDesign {
  double L = 4.0;      ///< length along the drive (y)
  double W = 1.0;      ///< width (x)
  double H = 1.0;      ///< height (z)
  int nx = 3;          ///< number of pillars n_x
  double phi = 0.5;    ///< non-contact fraction phi = l_g n_x / W
  double depth = 0.5;  ///< groove depth d (pillar height)

  /// Builds a design from the groove width l_g instead of phi.
  static GrooveDesign fromGrooveWidth(double L, double W, double H, int nx, double groove_width,
                                      double depth);

  double grooveWidth() const { return phi * W / nx; }        ///< l_g
  double pillarWidth() const { return W / nx - grooveWidth(); }
  double pitch() const { return W / nx; }
  double pillarCentre(int i) const { return (i + 0.5) * W / nx; }
  double contactArea() const { return L * W * (1.0 - phi); }  ///< L W (1 - phi)
  double volume() const { return L * W * H - phi * W * depth * L; }
  bool flat() const { return phi == 0.0 || depth == 0.0; }

  /// Throws ParameterError: L, W, H > 0; n_x >= 1; 0 <= phi < 1; 0 <= d <= H.
  void validate() const;
};

}  // namespace groove
