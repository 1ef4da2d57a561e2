// groove calibrate: fit the reduced model's alpha to FEM mu_M and S_c (Ceres).
//
//   groove calibrate runs/*.h5 --out alpha.json
//   groove calibrate --table fem.csv --fit S_c --loss huber --per-pressure --json
//   studies/calibrate/plot_collapse.py alpha.json --out collapse.png
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "log.hpp"
#include "command.hpp"
#include "common.hpp"
#include "groove/calibrate/calibration.hpp"
#include "groove/core/parameter.hpp"

namespace groove::app {
namespace {

nlohmann::json resultJson(const CalibrationResult& r) {
  return {{"alpha", r.alpha},
          {"std_error", r.std_error},
          {"ci95", {r.ci95_lo, r.ci95_hi}},
          {"t_0975", r.t975},
          {"n_points", r.n_points},
          {"n_residuals", r.n_residuals},
          {"dof", r.dof},
          {"s2", r.s2},
          {"residual_rms", r.residual_rms},
          {"rms_mu_M", r.rms_mu_M},
          {"rms_S_c", r.rms_S_c},
          {"at_bound", r.at_bound},
          {"iterations", r.iterations}};
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

class CalibrateCommand : public Command {
 public:
  void setup(CLI::App& cmd) override {
    cmd.footer("The result is a JSON file (--out) with alpha, std_error, ci95 and the points and "
               "calibrated curves; studies/calibrate/plot_collapse.py alpha.json --out "
               "collapse.png draws mu_M and S_c against kappa from it.");
    cmd.add_option("runs,--runs", runs_,
                   "FEM run files (groove simulate); the material comes from their /parameters")
        ->type_name("RUN.h5");
    reg_ = std::make_unique<ParamRegistry>(cmd);
    auto& r = *reg_;
    r.addConfigOption();
    r.add("calibrate", "table", &table_,
          "CSV table instead of run files: columns P_ext (or pext), phi, d (or depth), L, mu_M, "
          "S_c; optional H, mu_M_err, S_c_err")
        ->type_name("FILE.csv");
    r.add("calibrate", "fit", &fit_, "residuals in mu_M, S_c or both");
    r.add("calibrate", "weight-mu", &opt_.weight_mu, "weight of the mu_M residuals", "-");
    r.add("calibrate", "weight-sc", &opt_.weight_sc, "weight of the S_c residuals", "-");
    r.addFlag("calibrate", "use-errors", &opt_.use_errors,
              "divide each residual by the point's error estimate (mu_M_err, S_c_err; run files: "
              "/summary mu_M_error, S_c_error)");
    r.add("calibrate", "loss", &loss_, "robust loss: none, huber or cauchy");
    r.add("calibrate", "loss-scale", &opt_.loss_scale,
          "scale of the robust loss, in units of the weighted residuals", "-");
    r.add("calibrate", "alpha-min", &opt_.alpha_min, "lower bound of alpha, > 0", "-");
    r.add("calibrate", "alpha-max", &opt_.alpha_max, "upper bound of alpha, <= 1", "-");
    r.addFlag("calibrate", "allow-flat", &opt_.allow_kappa_free,
              "fit data with kappa = 0 everywhere (phi = 0 or d = 0): alpha then only scales "
              "alpha v_c H in S_c* (refused as not identifiable otherwise)");
    r.addFlag("calibrate", "per-pressure", &per_pressure_,
              "also fit one alpha per distinct P_ext (does one alpha suffice?)");
    r.add("calibrate", "curve-points", &curve_points_,
          "points of each calibrated curve against kappa in the JSON");
    r.add("output", "out", &out_, "calibration result (JSON), written atomically");
    r.addFlag("output", "json", &json_, "print one JSON object on stdout");
    addMaterial(r, material_);
    addFriction(r, friction_);
  }

  int run() override {
    // 1. Every input is read and checked before anything is written.
    reg_->applyConfig();
    opt_.fit = parseFitQuantity(fit_);
    opt_.loss = parseRobustLoss(loss_);
    opt_.validate();
    require("curve-points", curve_points_ >= 2 && curve_points_ <= 100000,
            "must be an integer in 2 <= curve-points <= 100000");
    if (reg_->writeConfigRequested()) {  // a template: the run files are positional, not in it
      reg_->writeConfig();
      return 0;
    }
    require("runs", runs_.empty() != table_.empty(),
            runs_.empty() ? "give FEM run files or --table FILE.csv"
                          : "give run files or --table, not both");
    requireWritable("out", out_);
    std::vector<CalibrationPoint> points;
    nlohmann::json skipped = nlohmann::json::array();
    if (!table_.empty()) {
      material_.validate();
      friction_.validate();
      points = readCalibrationTable(table_);
    } else {
      points = readRuns(skipped);
    }
    require(table_.empty() ? "runs" : "table", points.size() >= 2,
            "need at least 2 usable calibration points, got " + std::to_string(points.size()) +
                (skipped.empty() ? "" : " (" + std::to_string(skipped.size()) + " runs skipped)"));

    // 2. The fits (NotIdentifiable is a ParameterError: exit 2, nothing written).
    const CalibrationResult res = calibrateAlpha(points, material_, friction_, opt_);
    std::vector<PressureFit> per;
    if (per_pressure_) per = calibrateAlphaPerPressure(points, material_, friction_, opt_);
    for (const auto& n : res.notes) logLine("groove calibrate: warning: %s", n.c_str());

    // 3. Output.
    const nlohmann::json j = report(points, res, per, skipped);
    writeAtomically(j);
    if (json_)
      std::cout << j.dump(2) << "\n";
    else
      printText(j);
    return 0;
  }

 private:
  // Run files: usable points, the skipped ones with a warning, one material.
  std::vector<CalibrationPoint> readRuns(nlohmann::json& skipped) {
    std::vector<CalibrationPoint> points;
    std::optional<CalibrationRun> first;
    for (const auto& path : runs_) {
      CalibrationRun run = readCalibrationRun(path, "runs");
      if (!run.skipped.empty()) {
        logLine("groove calibrate: warning: skipping '%s': %s", path.c_str(), run.skipped.c_str());
        skipped.push_back({{"file", path}, {"reason", run.skipped}});
        continue;
      }
      if (!first) first = run;
      checkSameMaterial(*first, run);
      points.push_back(run.point);
    }
    if (first) {
      // Explicit flags must agree with what the runs were made with.
      auto flag = [&](const char* name, double given, double file) {
        if (reg_->given(name) && !same(given, file))
          throw ParameterError(name, std::string("parameter '") + name + "': " +
                                         std::to_string(given) + " disagrees with the run files (" +
                                         std::to_string(file) + "); leave it out to use theirs");
      };
      const Material& m = first->material;
      const Friction& f = first->friction;
      flag("E", material_.E, m.E), flag("nu", material_.nu, m.nu), flag("rho", material_.rho, m.rho);
      flag("eta1", material_.eta1, m.eta1), flag("eta2", material_.eta2, m.eta2);
      flag("mu-s", friction_.mu_s, f.mu_s), flag("mu-k", friction_.mu_k, f.mu_k);
      flag("vc", friction_.vc, f.vc);
      material_ = m;
      friction_ = f;
      material_.validate();
      friction_.validate();
    }
    return points;
  }

  // The closed form depends on E, nu, rho, eta1, eta2, mu_S, mu_K, v_c (not v_e, V).
  static void checkSameMaterial(const CalibrationRun& a, const CalibrationRun& b) {
    auto check = [&](const char* name, double x, double y) {
      if (!same(x, y))
        throw ParameterError("runs", std::string("parameter 'runs': the run files mix materials: ") +
                                         name + " = " + std::to_string(x) + " in '" + a.point.source +
                                         "' but " + std::to_string(y) + " in '" + b.point.source +
                                         "'; calibrate one material at a time");
    };
    check("E", a.material.E, b.material.E), check("nu", a.material.nu, b.material.nu);
    check("rho", a.material.rho, b.material.rho), check("eta1", a.material.eta1, b.material.eta1);
    check("eta2", a.material.eta2, b.material.eta2);
    check("mu-s", a.friction.mu_s, b.friction.mu_s), check("mu-k", a.friction.mu_k, b.friction.mu_k);
    check("vc", a.friction.vc, b.friction.vc);
  }

  nlohmann::json report(const std::vector<CalibrationPoint>& points, const CalibrationResult& res,
                        const std::vector<PressureFit>& per, const nlohmann::json& skipped) const {
    nlohmann::json j = resultJson(res);
    j["fit"] = toString(opt_.fit);
    j["loss"] = toString(opt_.loss);
    j["loss_scale"] = opt_.loss_scale;
    j["weights"] = {{"mu_M", opt_.weight_mu}, {"S_c", opt_.weight_sc}};
    j["use_errors"] = opt_.use_errors;
    j["alpha_bounds"] = {opt_.alpha_min, opt_.alpha_max};
    j["material"] = {{"E", material_.E}, {"nu", material_.nu}, {"rho", material_.rho},
                     {"eta1", material_.eta1}, {"eta2", material_.eta2}};
    j["friction"] = {{"mu_s", friction_.mu_s}, {"mu_k", friction_.mu_k}, {"vc", friction_.vc},
                     {"ve", friction_.ve}};
    j["source"] = table_.empty() ? nlohmann::json{{"runs", runs_}} : nlohmann::json{{"table", table_}};
    j["skipped"] = skipped;
    j["notes"] = res.notes;
    const bool fit_mu = opt_.fit != FitQuantity::Sc, fit_sc = opt_.fit != FitQuantity::MuM;
    auto orNull = [](bool b, double v) { return b ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["points"] = nlohmann::json::array();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      const auto& f = res.fits[i];
      j["points"].push_back({{"source", p.source}, {"pext", p.pext}, {"phi", p.phi},
                             {"depth", p.depth}, {"L", p.L}, {"H", p.H},
                             {"kappa", f.model.kappa}, {"mu_M", p.mu_M}, {"S_c", p.S_c},
                             {"mu_M_err", orNull(p.mu_M_err > 0, p.mu_M_err)},
                             {"S_c_err", orNull(p.S_c_err > 0, p.S_c_err)},
                             {"mu_M_model", f.model.mu_M}, {"S_c_model", f.model.S_c},
                             {"residual_mu_M", orNull(fit_mu, f.r_mu)},
                             {"residual_S_c", orNull(fit_sc, f.r_sc)}});
    }
    // Calibrated curves against kappa, one per (P_ext, L, H) in the data
    // (the paper's Figs. 10-11): the reduced model depends on the design only via kappa.
    j["curves"] = nlohmann::json::array();
    double kmax = 0.9;
    for (const auto& f : res.fits) kmax = std::max(kmax, std::min(0.99, f.model.kappa));
    for (const auto& p : points) {
      bool seen = false;
      for (const auto& c : j["curves"])
        seen |= same(c["pext"].get<double>(), p.pext) && same(c["L"].get<double>(), p.L) &&
                same(c["H"].get<double>(), p.H);
      if (seen) continue;
      nlohmann::json c = {{"pext", p.pext}, {"L", p.L}, {"H", p.H}};
      for (int k = 0; k < curve_points_; ++k) {
        const double kap = kmax * k / (curve_points_ - 1);
        const ModelValues v = reducedModelAtKappa(material_, friction_, p.pext, p.L, p.H, kap, res.alpha);
        c["kappa"].push_back(kap);
        c["S_c"].push_back(v.S_c);
        c["mu_M"].push_back(v.mu_M);
      }
      j["curves"].push_back(c);
    }
    if (per_pressure_) {
      j["per_pressure"] = nlohmann::json::array();
      for (const auto& pf : per) {
        nlohmann::json e = pf.result ? resultJson(*pf.result)
                                     : nlohmann::json{{"alpha", nullptr}, {"ci95", nullptr},
                                                      {"why", pf.why}};
        e["pext"] = pf.pext;
        e["n_points"] = pf.n_points;
        j["per_pressure"].push_back(e);
      }
    }
    j["out"] = out_;
    return j;
  }

  // Temporary name in the same directory, then rename: a reader sees the whole
  // file or none.
  void writeAtomically(const nlohmann::json& j) const {
    namespace fs = std::filesystem;
    const std::string tmp = out_ + ".tmp." + std::to_string(::getpid());
    {
      std::ofstream o(tmp);
      o << j.dump(2) << "\n";
      o.close();
      if (!o) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw ParameterError("out", "parameter 'out': cannot write '" + out_ + "'");
      }
    }
    fs::rename(tmp, out_);
  }

  void printText(const nlohmann::json& j) const {
    auto d = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    std::printf("calibration of alpha: %d points, %d residuals (fit %s, loss %s)\n",
                j["n_points"].get<int>(), j["n_residuals"].get<int>(),
                j["fit"].get<std::string>().c_str(), j["loss"].get<std::string>().c_str());
    std::printf("  alpha          %.6g +- %.3g (standard error)%s\n", d(j["alpha"]), d(j["std_error"]),
                j["at_bound"].get<bool>() ? "  AT ITS BOUND" : "");
    std::printf("  95%% interval   [%.6g, %.6g]  (t_0.975,%d = %.4g)\n", d(j["ci95"][0]),
                d(j["ci95"][1]), j["dof"].get<int>(), d(j["t_0975"]));
    std::printf("  residual rms   %.4g weighted; mu_M %.4g, S_c %.4g\n", d(j["residual_rms"]),
                d(j["rms_mu_M"]), d(j["rms_S_c"]));
    std::printf("  %-28s %7s %6s %6s %6s %8s %8s %6s %6s\n", "point", "P_ext", "phi", "d", "kappa",
                "mu_M", "model", "S_c", "model");
    for (const auto& p : j["points"]) {
      std::string src = p["source"].get<std::string>();
      if (src.size() > 28) src = "..." + src.substr(src.size() - 25);
      std::printf("  %-28s %7.4g %6.3g %6.3g %6.3f %8.5f %8.5f %6.4f %6.4f\n", src.c_str(),
                  d(p["pext"]), d(p["phi"]), d(p["depth"]), d(p["kappa"]), d(p["mu_M"]),
                  d(p["mu_M_model"]), d(p["S_c"]), d(p["S_c_model"]));
    }
    if (j.contains("per_pressure")) {
      std::printf("  per pressure:\n");
      for (const auto& e : j["per_pressure"]) {
        if (e["alpha"].is_null())
          std::printf("    P_ext %-8.4g (%d points): no fit: %s\n", d(e["pext"]),
                      e["n_points"].get<int>(), e["why"].get<std::string>().c_str());
        else
          std::printf("    P_ext %-8.4g (%d points): alpha %.6g +- %.3g, 95%% [%.6g, %.6g]\n",
                      d(e["pext"]), e["n_points"].get<int>(), d(e["alpha"]), d(e["std_error"]),
                      d(e["ci95"][0]), d(e["ci95"][1]));
      }
    }
    std::printf("wrote %s (plot: studies/calibrate/plot_collapse.py %s --out collapse.png)\n",
                out_.c_str(), out_.c_str());
  }

  std::unique_ptr<ParamRegistry> reg_;
  std::vector<std::string> runs_;
  std::string table_, fit_ = "both", loss_ = "none", out_ = "alpha.json";
  CalibrationOptions opt_;
  int curve_points_ = 101;
  bool per_pressure_ = false, json_ = false;
  Material material_;
  Friction friction_;
};

}  // namespace

std::unique_ptr<Command> makeCalibrateCommand() { return std::make_unique<CalibrateCommand>(); }

}  // namespace groove::app
