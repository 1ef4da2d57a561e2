#include "groove/calibrate/calibration.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "groove/reduced/reduced_model.hpp"
#include "groove/runfile/run_file.hpp"

namespace groove {

namespace {

bool finite(double v) { return std::isfinite(v); }

// The closed form at one design, templated so that Ceres differentiates it:
// kappa (eq. def_kappa), S_c = min(S_c*, 1) (eq. sc_real), mu_M (eq. muM_Sc).
template <typename T>
void closedForm(const Material& m, const Friction& f, double pext, double L, double H,
                const T& kap, const T& alpha, T& sc_star, T& sc, T& mu) {
  Loading ld;
  ld.pext = pext;
  sc_star = scStar(m, f, ld, L, H, kap, alpha);
  sc = sc_star > T(1.0) ? T(1.0) : sc_star;
  mu = f.mu_k + (f.mu_s - f.mu_k) * sc;
}

// One residual: weight (model - FEM) / sigma for mu_M or for S_c of one point.
struct Residual {
  CalibrationPoint p;
  Material m;
  Friction f;
  bool mu;     // mu_M (true) or S_c
  double w;    // weight / sigma
  template <typename T>
  bool operator()(const T* alpha, T* r) const {
    const T kap = kappa(p.phi, p.depth, p.H, alpha[0]);
    T sc_star, sc, muM;
    closedForm(m, f, p.pext, p.L, p.H, kap, alpha[0], sc_star, sc, muM);
    r[0] = mu ? w * (muM - p.mu_M) : w * (sc - p.S_c);
    return true;
  }
};

double effectiveWeight(const CalibrationPoint& p, bool mu, const CalibrationOptions& o) {
  const double w = mu ? o.weight_mu : o.weight_sc;
  if (!o.use_errors) return w;
  const double sigma = mu ? p.mu_M_err : p.S_c_err;
  require("use-errors", sigma > 0 && finite(sigma),
          p.source + " has no " + (mu ? "mu_M" : "S_c") + " error estimate (needed by --use-errors)");
  return w / sigma;
}

bool samePressure(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); }

}  // namespace

void validate(const CalibrationPoint& p, const std::string& parameter) {
  auto check = [&](const char* name, double v, const Range& r) {
    if (!finite(v) || !r.contains(v))
      throw ParameterError(parameter, "parameter '" + parameter + "': " + p.source + ": " + name +
                                          " = " + std::to_string(v) + " is outside " +
                                          r.describe(name));
  };
  check("P_ext", p.pext, positive());
  check("L", p.L, positive());
  check("H", p.H, positive());
  check("phi", p.phi, halfOpen(0.0, 1.0));
  check("d", p.depth, closedInterval(0.0, p.H));
  check("mu_M", p.mu_M, openInterval(-INFINITY, INFINITY));
  check("S_c", p.S_c, closedInterval(0.0, 1.0));
}

FitQuantity parseFitQuantity(const std::string& s) {
  if (s == "mu_M" || s == "mu-M") return FitQuantity::MuM;
  if (s == "S_c" || s == "S-c") return FitQuantity::Sc;
  if (s == "both") return FitQuantity::Both;
  throw ParameterError("fit", "parameter 'fit': must be mu_M, S_c or both, not '" + s + "'");
}
RobustLoss parseRobustLoss(const std::string& s) {
  if (s == "none") return RobustLoss::None;
  if (s == "huber") return RobustLoss::Huber;
  if (s == "cauchy") return RobustLoss::Cauchy;
  throw ParameterError("loss", "parameter 'loss': must be none, huber or cauchy, not '" + s + "'");
}
const char* toString(FitQuantity q) {
  return q == FitQuantity::MuM ? "mu_M" : q == FitQuantity::Sc ? "S_c" : "both";
}
const char* toString(RobustLoss l) {
  return l == RobustLoss::None ? "none" : l == RobustLoss::Huber ? "huber" : "cauchy";
}

void CalibrationOptions::validate() const {
  require("weight-mu", weight_mu, positive());
  require("weight-sc", weight_sc, positive());
  require("loss-scale", loss_scale, positive());
  require("alpha-max", alpha_max, Range{0.0, 1.0, true, false});
  require("alpha-min", alpha_min, openInterval(0.0, alpha_max));
}

ModelValues reducedModelAtKappa(const Material& m, const Friction& f, double pext, double L,
                                double H, double kap, double alpha) {
  ModelValues v{kap, 0, 0, 0};
  closedForm(m, f, pext, L, H, kap, alpha, v.S_c_star, v.S_c, v.mu_M);
  return v;
}

ModelValues reducedModelAt(const Material& m, const Friction& f, double pext, double phi,
                           double depth, double L, double H, double alpha) {
  return reducedModelAtKappa(m, f, pext, L, H, kappa(phi, depth, H, alpha), alpha);
}

namespace {

// Inputs: valid points, at least 2, and whether alpha enters kappa at any of them
// (returns true where it does not, which --allow-flat must accept).
bool checkInputs(const std::vector<CalibrationPoint>& points, const Material& m, const Friction& f,
                 const CalibrationOptions& opt) {
  m.validate();
  f.validate();
  opt.validate();
  require("points", points.size() >= 2,
          "need at least 2 calibration points, got " + std::to_string(points.size()));
  for (const auto& p : points) validate(p, "points");
  const bool kappa_free = std::all_of(points.begin(), points.end(), [&](const CalibrationPoint& p) {
    return p.phi == 0 || p.depth == 0;
  });
  if (kappa_free && !opt.allow_kappa_free)
    throw NotIdentifiable(
        "every point has kappa = 0 (phi = 0 or d = 0), where alpha does not enter kappa: the "
        "groove model's alpha is not determined (it enters S_c* only as the product "
        "alpha v_c H; --allow-flat fits that product anyway)");
  return kappa_free;
}

// The least-squares problem in alpha: one residual block per point and fitted
// quantity, so that a robust loss down-weights one bad measurement, not a whole point.
class AlphaProblem {
 public:
  AlphaProblem(const std::vector<CalibrationPoint>& points, const Material& m, const Friction& f,
               const CalibrationOptions& opt)
      : opt_(opt) {
    for (const auto& p : points) {
      if (opt.fit != FitQuantity::Sc) residuals_.push_back({p, m, f, true, effectiveWeight(p, true, opt)});
      if (opt.fit != FitQuantity::MuM) residuals_.push_back({p, m, f, false, effectiveWeight(p, false, opt)});
    }
    ceres::LossFunction* loss = nullptr;  // shared; the problem deletes it once
    if (opt.loss == RobustLoss::Huber) loss = new ceres::HuberLoss(opt.loss_scale);
    if (opt.loss == RobustLoss::Cauchy) loss = new ceres::CauchyLoss(opt.loss_scale);
    for (const auto& r : residuals_)
      problem_.AddResidualBlock(new ceres::AutoDiffCostFunction<Residual, 1, 1>(new Residual(r)), loss,
                                &alpha_);
    problem_.SetParameterLowerBound(&alpha_, 0, opt.alpha_min);
    problem_.SetParameterUpperBound(&alpha_, 0, opt.alpha_max);
  }

  // Starts from the best of a log-spaced scan (the kink of kappa at d = alpha H and
  // the cap S_c <= 1 can leave local minima a local solver would settle in), then
  // solves.
  ceres::Solver::Summary solve() {
    double best = opt_.alpha_min, best_cost = INFINITY;
    constexpr int kScan = 64;
    for (int k = 0; k < kScan; ++k) {
      const double a = opt_.alpha_min * std::pow(opt_.alpha_max / opt_.alpha_min, k / double(kScan - 1));
      const double c = cost(a);
      if (c < best_cost) best = a, best_cost = c;
    }
    alpha_ = best;
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.function_tolerance = 1e-15;
    so.gradient_tolerance = 1e-16;
    so.parameter_tolerance = 1e-14;
    so.max_num_iterations = 200;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem_, &summary);
    if (!summary.IsSolutionUsable())
      throw std::runtime_error("Ceres found no usable solution: " + summary.message);
    return summary;
  }

  // The raw (not robustified) sensitivity of the residuals to a relative change of
  // alpha, d r / d ln alpha, by forward-mode differentiation: throws where alpha is
  // not determined. Returns the raw residual sum of squares.
  double checkIdentifiable(const std::vector<CalibrationPoint>& points, const Material& m,
                           const Friction& f) const {
    double sens2 = 0, w2 = 0, rss = 0;
    for (const auto& r : residuals_) {
      using J = ceres::Jet<double, 1>;
      const J a(alpha_, 0);
      J out;
      r(&a, &out);
      sens2 += std::pow(out.v[0] * alpha_, 2);
      w2 += r.w * r.w;
      rss += out.a * out.a;
    }
    if (std::sqrt(sens2) > 1e-9 * std::sqrt(w2)) return rss;
    const bool saturated = std::all_of(points.begin(), points.end(), [&](const CalibrationPoint& p) {
      return !(reducedModelAt(m, f, p.pext, p.phi, p.depth, p.L, p.H, alpha_).S_c_star < 1.0);
    });
    if (saturated)
      throw NotIdentifiable("S_c* >= 1 at every point for alpha near " + std::to_string(alpha_) +
                            ": there the model gives S_c = 1 and mu_M = mu_S whatever alpha is");
    throw NotIdentifiable("the residuals do not change with alpha");
  }

  // Ceres' (J^T J)^-1 is for unit residual variance: the caller scales it by s^2.
  double covariance() {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    ceres::Covariance covariance(co);
    double c_aa = 0;
    if (!covariance.Compute(std::vector<const double*>{&alpha_}, &problem_) ||
        !covariance.GetCovarianceBlock(&alpha_, &alpha_, &c_aa) || !(c_aa > 0) || !finite(c_aa))
      throw NotIdentifiable("the covariance of alpha is rank-deficient");
    return c_aa;
  }

  double alpha() const { return alpha_; }
  int residuals() const { return int(residuals_.size()); }

 private:
  double cost(double a) {
    alpha_ = a;
    double c = 0;
    problem_.Evaluate(ceres::Problem::EvaluateOptions(), &c, nullptr, nullptr, nullptr);
    return c;
  }

  const CalibrationOptions& opt_;
  std::vector<Residual> residuals_;
  double alpha_ = 0.2;
  ceres::Problem problem_;
};

// The residual table, and the caveats of a fit on its bound or without kappa.
void describeFit(const std::vector<CalibrationPoint>& points, const Material& m, const Friction& f,
                 const CalibrationOptions& opt, bool kappa_free, CalibrationResult& res) {
  const double alpha = res.alpha;
  double smu = 0, ssc = 0;
  for (const auto& p : points) {
    PointFit pf;
    pf.model = reducedModelAt(m, f, p.pext, p.phi, p.depth, p.L, p.H, alpha);
    if (opt.fit != FitQuantity::Sc) pf.r_mu = effectiveWeight(p, true, opt) * (pf.model.mu_M - p.mu_M);
    if (opt.fit != FitQuantity::MuM) pf.r_sc = effectiveWeight(p, false, opt) * (pf.model.S_c - p.S_c);
    smu += std::pow(pf.model.mu_M - p.mu_M, 2);
    ssc += std::pow(pf.model.S_c - p.S_c, 2);
    res.fits.push_back(pf);
  }
  res.rms_mu_M = std::sqrt(smu / points.size());
  res.rms_S_c = std::sqrt(ssc / points.size());
  const double span = opt.alpha_max - opt.alpha_min;
  res.at_bound = alpha <= opt.alpha_min + 1e-9 * span || alpha >= opt.alpha_max - 1e-9 * span;
  if (res.at_bound)
    res.notes.push_back("alpha = " + std::to_string(alpha) +
                        " sits on its bound: the data want it beyond [alpha-min, alpha-max], and "
                        "the interval is not meaningful there");
  if (kappa_free)
    res.notes.push_back("every point has kappa = 0 (phi = 0 or d = 0): alpha is fixed only through "
                        "the product alpha v_c H in S_c*, not through the kappa scaling");
}

}  // namespace

CalibrationResult calibrateAlpha(const std::vector<CalibrationPoint>& points, const Material& m,
                                 const Friction& f, const CalibrationOptions& opt) {
  const bool kappa_free = checkInputs(points, m, f, opt);
  AlphaProblem problem(points, m, f, opt);
  const ceres::Solver::Summary summary = problem.solve();
  CalibrationResult res;
  res.alpha = problem.alpha();
  res.iterations = int(summary.iterations.size());
  res.n_points = int(points.size());
  res.n_residuals = problem.residuals();
  res.dof = res.n_residuals - 1;
  const double rss = problem.checkIdentifiable(points, m, f);
  // Standard error: s^2 = 2 cost / (n - 1) (= RSS / (n - 1) without a robust loss).
  const double c_aa = problem.covariance();
  res.s2 = 2.0 * summary.final_cost / res.dof;
  res.std_error = std::sqrt(res.s2 * c_aa);
  res.t975 = studentTQuantile(0.975, res.dof);
  res.ci95_lo = res.alpha - res.t975 * res.std_error;
  res.ci95_hi = res.alpha + res.t975 * res.std_error;
  res.residual_rms = std::sqrt(rss / res.n_residuals);
  describeFit(points, m, f, opt, kappa_free, res);
  return res;
}

std::vector<PressureFit> calibrateAlphaPerPressure(const std::vector<CalibrationPoint>& points,
                                                   const Material& m, const Friction& f,
                                                   const CalibrationOptions& opt) {
  std::vector<double> pressures;
  for (const auto& p : points)
    if (std::none_of(pressures.begin(), pressures.end(), [&](double q) { return samePressure(q, p.pext); }))
      pressures.push_back(p.pext);
  std::sort(pressures.begin(), pressures.end());
  std::vector<PressureFit> out;
  for (double q : pressures) {
    std::vector<CalibrationPoint> group;
    for (const auto& p : points)
      if (samePressure(q, p.pext)) group.push_back(p);
    PressureFit pf{q, int(group.size()), std::nullopt, ""};
    if (group.size() < 2) {
      pf.why = "fewer than 2 points";
    } else {
      try {
        pf.result = calibrateAlpha(group, m, f, opt);
      } catch (const NotIdentifiable& e) {
        pf.why = e.what();
      }
    }
    out.push_back(std::move(pf));
  }
  return out;
}

// ---------------------------------------------------------------------------
// Student t quantile (for the confidence interval with n - 1 dof).

namespace {
// Continued fraction of I_x(a, b), modified Lentz (converges for x < (a+1)/(a+b+2)).
double betaContinuedFraction(double a, double b, double x) {
  const double tiny = 1e-300, eps = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  d = 1 / (std::abs(d) < tiny ? tiny : d);
  double h = d;
  // One Lentz update with the partial numerator aa; returns the factor applied to h.
  auto step = [&](double aa) {
    d = 1 + aa * d;
    d = 1 / (std::abs(d) < tiny ? tiny : d);
    c = 1 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    h *= d * c;
    return d * c;
  };
  for (int k = 1; k <= 10000; ++k) {
    const double m2 = 2.0 * k;
    step(k * (b - k) * x / ((a + m2 - 1) * (a + m2)));                           // even term
    if (std::abs(step(-(a + k) * (a + b + k) * x / ((a + m2) * (a + m2 + 1))) - 1) < eps)  // odd
      return h;
  }
  return h;
}
}  // namespace

double incompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * betaContinuedFraction(a, b, x) / a;
  return 1 - front * betaContinuedFraction(b, a, 1 - x) / b;
}

double studentTCdf(double t, double dof) {
  // P(|T| > |t|) = I_{nu/(nu+t^2)}(nu/2, 1/2)
  const double tail = 0.5 * incompleteBeta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0 ? 1 - tail : tail;
}

double studentTQuantile(double p, double dof) {
  require("p", p, openInterval(0.0, 1.0));
  require("dof", dof, positive());
  if (p < 0.5) return -studentTQuantile(1 - p, dof);
  double lo = 0, hi = 1;
  while (studentTCdf(hi, dof) < p) lo = hi, hi *= 2;
  while (hi - lo > 1e-13 * std::max(1.0, hi)) {
    const double mid = 0.5 * (lo + hi);
    (studentTCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---------------------------------------------------------------------------
// Readers.

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}
}  // namespace

std::vector<CalibrationPoint> readCalibrationTable(const std::string& path) {
  auto fail = [&](const std::string& msg) {
    throw ParameterError("table", "parameter 'table': " + msg);
  };
  std::ifstream in(path);
  if (!in) fail("cannot read '" + path + "'");

  // Column roles; aliases as the paper and DESIGN.md spell them.
  enum Col { Pext, Phi, Depth, Len, MuM, Sc, Hgt, MuErr, ScErr };
  const std::map<std::string, Col> names = {
      {"P_ext", Pext}, {"pext", Pext}, {"phi", Phi},     {"d", Depth},        {"depth", Depth},
      {"L", Len},      {"mu_M", MuM},  {"S_c", Sc},      {"H", Hgt},          {"mu_M_err", MuErr},
      {"S_c_err", ScErr}};
  const char* required[] = {"P_ext (or pext)", "phi", "d (or depth)", "L", "mu_M", "S_c"};
  std::map<Col, std::size_t> where;
  std::vector<std::string> header;
  std::vector<CalibrationPoint> pts;
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = splitCsv(t);
    const std::string at = path + ":" + std::to_string(lineno);
    if (header.empty()) {
      header = cells;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const auto it = names.find(cells[i]);
        if (it == names.end()) continue;
        if (where.count(it->second)) fail(at + ": column '" + cells[i] + "' given twice (or with its alias)");
        where[it->second] = i;
      }
      for (int c = Pext; c <= Sc; ++c)
        if (!where.count(Col(c)))
          fail(path + " has no column '" + required[c] +
               "' (the header needs P_ext, phi, d, L, mu_M, S_c; optional H, mu_M_err, S_c_err)");
      continue;
    }
    if (cells.size() != header.size())
      fail(at + ": " + std::to_string(cells.size()) + " fields, the header has " +
           std::to_string(header.size()));
    auto value = [&](Col c, double fallback, bool optional) {
      if (!where.count(c)) return fallback;
      const std::string& s = cells[where.at(c)];
      const std::string& name = header[where.at(c)];
      if (s.empty() && optional) return fallback;
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0') fail(at + ": column '" + name + "': '" + s + "' is not a number");
      if (!finite(v)) fail(at + ": column '" + name + "': '" + s + "' is not finite");
      return v;
    };
    CalibrationPoint p;
    p.source = at;
    p.pext = value(Pext, 0, false);
    p.phi = value(Phi, 0, false);
    p.depth = value(Depth, 0, false);
    p.L = value(Len, 0, false);
    p.mu_M = value(MuM, 0, false);
    p.S_c = value(Sc, 0, false);
    p.H = value(Hgt, 1.0, false);
    p.mu_M_err = value(MuErr, -1, true);
    p.S_c_err = value(ScErr, -1, true);
    validate(p, "table");
    pts.push_back(p);
  }
  if (header.empty()) fail("'" + path + "' is empty (no header)");
  return pts;
}

CalibrationRun readCalibrationRun(const std::string& path, const std::string& parameter) {
  checkRunFile(path, parameter);
  auto fail = [&](const std::string& msg) {
    throw ParameterError(parameter, "parameter '" + parameter + "': '" + path + "': " + msg);
  };
  // A number (double or integer attribute), or nullopt when it is missing.
  auto number = [&](const char* obj, const char* name) -> std::optional<double> {
    try {
      const Attribute a = readAttribute(path, obj, name);
      if (const auto* d = std::get_if<double>(&a)) return *d;
      if (const auto* i = std::get_if<long long>(&a)) return double(*i);
      fail(std::string(obj) + "@" + name + " is not a number");
    } catch (const ParameterError&) {
      throw;
    } catch (const std::exception&) {
    }
    return std::nullopt;
  };
  // Schema version 1 (no /@schema_version) differs here only in its keys: mu-s, not mu_s.
  const long long schema = runFileSchema(path, parameter);
  if (schema != 1 && schema != kRunFileSchema)
    fail("has run-file schema version " + std::to_string(schema) + "; this groove reads version " +
         std::to_string(kRunFileSchema) + " (and version 1)");
  auto param = [&](std::string name) {
    if (schema == 1) std::replace(name.begin(), name.end(), '_', '-');
    const auto v = number("/parameters", name.c_str());
    if (!v) fail("no /parameters@" + name + " (not a FEM run file?)");
    return *v;
  };
  std::string model;
  try {
    model = std::get<std::string>(readAttribute(path, "/parameters", "model"));
  } catch (const std::exception&) {
    fail("no /parameters@model string");
  }
  if (model != "fem-3d")
    fail("is a '" + model + "' run; calibration needs FEM runs (model 'fem-3d')");

  CalibrationRun run;
  CalibrationPoint& p = run.point;
  p.source = path;
  p.pext = param("pext");
  p.phi = param("phi");
  p.depth = param("depth");
  p.L = param("L");
  p.H = param("H");
  run.material = {param("E"), param("nu"), param("rho"), param("eta1"), param("eta2")};
  run.friction = {param("mu_s"), param("mu_k"), param("vc"), param("ve")};

  const auto periodic = number("/summary", "periodic");
  const auto mu = number("/summary", "mu_M"), sc = number("/summary", "S_c");
  if (!periodic || *periodic == 0) run.skipped = "the stick-slip is not periodic";
  else if (!mu || !finite(*mu)) run.skipped = "it has no mu_M";
  else if (!sc || !finite(*sc)) run.skipped = "it has no S_c";
  if (!run.skipped.empty()) return run;
  p.mu_M = *mu;
  p.S_c = *sc;
  p.mu_M_err = number("/summary", "mu_M_error").value_or(-1);
  p.S_c_err = number("/summary", "S_c_error").value_or(-1);
  validate(p, parameter);
  return run;
}

}  // namespace groove
