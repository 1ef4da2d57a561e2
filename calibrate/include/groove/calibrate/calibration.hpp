#pragma once
// Calibration of the reduced model's alpha against FEM measurements (paper
// Sect. 3.2: "we set alpha = 0.2 to semi-quantitatively reproduce the results of
// the FEM simulations"). The FEM gives (mu_M, S_c) at designs (P_ext, phi, d, L, H);
// the closed form S_c = min(S_c*(kappa(phi, d; alpha), alpha), 1),
// mu_M = mu_K + (mu_S - mu_K) S_c (eqs. sc_real, muM_Sc) is fitted to them by
// Ceres, bounded, with automatic differentiation through the closed form.
//
// alpha enters twice: through kappa = phi d / (alpha H) (the grooves) and through
// the layer height alpha H in the friction drive of S_c* (also at phi = 0, where
// it appears only as the product alpha v_c H). Flat-block data therefore fix alpha
// too, but not the kappa scaling, so such data are refused as not identifiable
// unless asked for (allow_kappa_free); so is a fit whose residuals do not change
// with alpha (every S_c* >= 1, say).
#include <optional>
#include <string>
#include <vector>

#include "groove/core/parameter.hpp"
#include "groove/core/physics.hpp"

namespace groove {

/// One FEM measurement and the design and loading it was made at.
struct CalibrationPoint {
  double pext = 0.003, phi = 0, depth = 0, L = 4, H = 1;
  double mu_M = 0, S_c = 0;
  double mu_M_err = -1, S_c_err = -1;  ///< discretisation error estimates (< 0: none)
  std::string source;                   ///< the run file, or "table.csv:line"
};

/// Throws ParameterError(parameter) naming p.source unless the point is usable:
/// finite values, P_ext, L, H > 0, 0 <= phi < 1, 0 <= d <= H, 0 <= S_c <= 1.
void validate(const CalibrationPoint& p, const std::string& parameter);

enum class FitQuantity { MuM, Sc, Both };
enum class RobustLoss { None, Huber, Cauchy };
FitQuantity parseFitQuantity(const std::string& s);  ///< "mu_M", "S_c", "both"
RobustLoss parseRobustLoss(const std::string& s);    ///< "none", "huber", "cauchy"
const char* toString(FitQuantity q);
const char* toString(RobustLoss l);

struct CalibrationOptions {
  FitQuantity fit = FitQuantity::Both;
  double weight_mu = 1.0, weight_sc = 1.0;  ///< residual = weight (model - FEM) / sigma
  bool use_errors = false;  ///< sigma = the point's error estimate (else 1)
  RobustLoss loss = RobustLoss::None;
  double loss_scale = 0.02;  ///< in units of the weighted residuals
  double alpha_min = 1e-3, alpha_max = 1.0;
  /// Fit data with kappa = 0 everywhere (alpha then only scales alpha v_c H);
  /// refused as not identifiable otherwise.
  bool allow_kappa_free = false;
  /// Throws ParameterError: weights, loss-scale > 0; 0 < alpha-min < alpha-max <= 1.
  void validate() const;
};

/// The reduced model at one point: kappa, S_c = min(S_c*, 1), mu_M.
struct ModelValues {
  double kappa, S_c_star, S_c, mu_M;
};
ModelValues reducedModelAt(const Material& m, const Friction& f, double pext, double phi,
                           double depth, double L, double H, double alpha);
/// The same with kappa given directly (the calibrated curves against kappa).
ModelValues reducedModelAtKappa(const Material& m, const Friction& f, double pext, double L,
                                double H, double kappa, double alpha);

struct PointFit {
  ModelValues model;            ///< at the calibrated alpha
  double r_mu = 0, r_sc = 0;    ///< weighted residuals (0 when not fitted)
};

struct CalibrationResult {
  double alpha = 0;
  double std_error = 0;            ///< sqrt(s^2 (J^T J)^-1), s^2 = 2 cost / (n - 1)
  double ci95_lo = 0, ci95_hi = 0;  ///< alpha -+ t_{0.975, n-1} std_error
  double t975 = 0;
  int n_points = 0;
  int n_residuals = 0;  ///< n: one per point and fitted quantity
  int dof = 0;          ///< n - 1
  double s2 = 0;        ///< residual variance
  double residual_rms = 0;              ///< sqrt(sum r^2 / n), weighted residuals
  double rms_mu_M = 0, rms_S_c = 0;     ///< unweighted model - FEM, over all points
  bool at_bound = false;                ///< alpha sits on alpha-min or alpha-max
  int iterations = 0;
  std::vector<PointFit> fits;           ///< one per point, in input order
  std::vector<std::string> notes;       ///< caveats worth a warning line
};

/// Raised when the residuals do not depend on alpha: parameter "alpha", exit status 2.
class NotIdentifiable : public ParameterError {
 public:
  explicit NotIdentifiable(const std::string& why)
      : ParameterError("alpha", "alpha is not identifiable from these data (" + why + ")") {}
};

/// Least-squares fit of alpha. Throws ParameterError on bad points (fewer than 2)
/// or options, NotIdentifiable when alpha is not determined by the data.
CalibrationResult calibrateAlpha(const std::vector<CalibrationPoint>& points, const Material& m,
                                 const Friction& f, const CalibrationOptions& opt);

/// One fit per distinct P_ext (relative tolerance 1e-9), in increasing P_ext.
struct PressureFit {
  double pext = 0;
  int n_points = 0;
  std::optional<CalibrationResult> result;  ///< empty when it could not be fitted
  std::string why;                          ///< and why not
};
std::vector<PressureFit> calibrateAlphaPerPressure(const std::vector<CalibrationPoint>& points,
                                                   const Material& m, const Friction& f,
                                                   const CalibrationOptions& opt);

/// Regularized incomplete beta function I_x(a, b) (continued fraction).
double incompleteBeta(double a, double b, double x);
/// Student t distribution: CDF and quantile (bisection on the CDF, |error| < 1e-12).
double studentTCdf(double t, double dof);
double studentTQuantile(double p, double dof);

/// Reads a calibration table: CSV with a header naming the columns P_ext (or pext),
/// phi, d (or depth), L, mu_M, S_c; optional H (default 1), mu_M_err, S_c_err (an
/// empty field: no estimate); other columns are ignored; '#' lines are comments.
/// Throws ParameterError("table") naming the file, line and column.
std::vector<CalibrationPoint> readCalibrationTable(const std::string& path);

/// One FEM run file as a calibration point, with the material it was run with.
struct CalibrationRun {
  CalibrationPoint point;
  Material material;
  Friction friction;
  std::string skipped;  ///< non-empty: why the run cannot be used (not periodic, ...)
};
/// Throws ParameterError(parameter) unless path is a groove FEM run file
/// (model "fem-3d") with the design and material in /parameters.
CalibrationRun readCalibrationRun(const std::string& path, const std::string& parameter = "runs");

}  // namespace groove
