// groove theory: the reduced model of the paper (Sect. 3.2, appendix D).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "log.hpp"
#include "command.hpp"
#include "common.hpp"
#include "groove/core/parameter.hpp"
#include "groove/optimize/target.hpp"
#include "groove/reduced/reduced_dynamics.hpp"
#include "groove/reduced/reduced_model.hpp"

namespace groove::app {
namespace {

class TheoryCommand : public Command {
 public:
  void setup(CLI::App& cmd) override {
    reg_ = std::make_unique<ParamRegistry>(cmd);
    auto& r = *reg_;
    r.addConfigOption();
    addBlockParameters(r, loading_, design_, material_, friction_);
    r.add("reduced", "alpha", &alpha_, "height fraction alpha of the slipping layer, 0 < alpha <= 1",
          "-");
    r.add("reduced", "s-tilde", &s_eval_,
          "evaluate the growth rate lambda_1 and the stability of mode 1 at this S~ "
          "(default: at S_c*)", "-")
        ->default_str("S_c*");
    r.add("reduced", "profile-u", &profile_u_,
          "print the quasi-static profiles q_0 and q_a(y; U) at this plate displacement U",
          "length")
        ->default_str("none");
    r.add("reduced", "profile-points", &profile_points_, "points of the printed profile");
    r.add("reduced", "target-mu", &target_mu_,
          "also invert the model: the kappa that gives this mu_M (with phi <= phi-max)", "-")
        ->default_str("none");
    r.add("reduced", "phi-max", &phi_max_, "largest phi allowed when inverting, 0 <= phi-max < 1",
          "-");
    r.addFlag("output", "json", &json_, "print one JSON object on stdout");
    r.addFlag("simulate", "simulate", &simulate_,
              "also solve the 1D reduced dynamics (eq. eom_ldl_continuum) to stick-slip");
    r.add("simulate", "out", &out_, "HDF5 run file of the simulation (with an .xdmf beside it)");
    r.add("simulate", "elements", &dyn_.elements, "linear elements along L");
    r.add("simulate", "start", &start_, "initial state: q0 (post-slip profile) or rest");
    r.add("simulate", "t-ramp", &dyn_.t_ramp,
          "time over which the plate accelerates to V (-1: eta_t/E1; 0: abrupt)", "time");
    r.add("simulate", "tol", &dyn_.tol, "relative local-error tolerance of adaptive steps", "-");
    r.add("simulate", "dt", &dyn_.dt, "fixed time step (0: adaptive)", "time");
    r.add("simulate", "dt-max", &dyn_.dt_max, "largest adaptive step (0: L 1e-4 / V)", "time");
    r.add("simulate", "u-max", &dyn_.u_max, "stop at this plate displacement (0: no bound)",
          "length");
    r.add("simulate", "cycles", &dyn_.cycles, "stop after this many bulk slips (0: no bound)");
    r.addFlag("simulate", "until-periodic", &dyn_.stop_when_periodic,
              "stop once the stick-slip is periodic");
    r.add("simulate", "periodic-tol", &dyn_.analysis.periodic_tol,
          "relative spread of successive mu_M peaks that counts as periodic", "-");
  }

  int run() override {
    // 1. Resolve and validate every input before any work or output.
    reg_->applyConfig();
    const GrooveDesign g = design_.resolve(*reg_);
    const ReducedModel model(material_, friction_, loading_, g, alpha_);
    if (reg_->given("s-tilde")) require("s-tilde", s_eval_, Range{0.0, 1.0, true, false});
    if (reg_->given("profile-u")) require("profile-u", profile_u_, nonNegative());
    require("profile-points", profile_points_ >= 2 && profile_points_ <= 100000,
            "must be an integer in 2 <= profile-points <= 100000");
    require("phi-max", phi_max_, halfOpen(0.0, 1.0));
    if (reg_->given("target-mu")) {
      GrooveDesign flat = g;
      flat.phi = 0;
      const ReducedModel flat_model(material_, friction_, loading_, flat, alpha_);
      target_kappa_ = kappaForTarget(flat_model, target_mu_, phi_max_);  // throws when unreachable
      const auto r = reachableRange(flat_model, phi_max_);
      target_range_ = {r.mu_min, r.mu_max};
    }
    require("start", start_ == "q0" || start_ == "rest", "must be 'q0' or 'rest'");
    dyn_.start = start_ == "rest" ? ReducedDynamicsOptions::Start::Rest
                                  : ReducedDynamicsOptions::Start::PostSlip;
    if (simulate_) {
      dyn_.validate();
      if (!out_.empty()) requireWritable("out", out_);
    } else {
      require("out", out_.empty(), "--out needs --simulate");
    }
    if (reg_->writeConfigRequested()) {
      reg_->writeConfig();
      return 0;
    }

    // 2. Closed forms.
    nlohmann::json j;
    closedForms(model, j);
    // 3. The 1D dynamics.
    if (simulate_) simulate(model, j);
    if (json_) {
      std::cout << j.dump(2) << "\n";
    } else {
      printText(j);
    }
    return 0;
  }

 private:
  void closedForms(const ReducedModel& m, nlohmann::json& j) const {
    const double S = reg_->given("s-tilde") ? s_eval_ : std::min(m.ScStar(), 1.0);
    const auto l1 = m.lambda(1, S);
    j["kappa"] = m.kappa();
    j["alpha"] = m.alpha();
    j["E1"] = m.material().E1();
    j["eta_t"] = m.material().etaT();
    j["S_c_star"] = m.ScStar();
    j["S_c_approx"] = m.ScApprox();
    j["S_c"] = m.Sc();
    j["mu_M"] = m.muM();
    j["mu_M_approx"] = m.muMApprox();
    j["U_c"] = m.UOfStilde(m.Sc());
    if (reg_->given("target-mu")) {
      const double H = m.design().H, a = m.alpha();
      // Two members of the family with this kappa: grooves deeper than alpha H
      // (phi = kappa), and the widest grooves allowed (d = kappa alpha H / phi-max).
      j["target"] = {{"mu_M", target_mu_},
                     {"kappa", target_kappa_},
                     {"reachable", target_range_},
                     {"deep_design", {{"phi", target_kappa_}, {"depth_min", a * H}}},
                     {"wide_design",
                      {{"phi", phi_max_},
                       {"depth", phi_max_ > 0 ? target_kappa_ * a * H / phi_max_ : 0.0}}}};
    }
    j["stability"] = {{"S_tilde", S},
                      {"lambda_1", {l1.real(), l1.imag()}},
                      {"mode_1", toString(m.classify(S))},
                      {"re_lambda_1_sign_change", m.ScApprox()},
                      {"im_lambda_1_vanishes", m.ScStar()}};
    if (reg_->given("profile-u")) {
      nlohmann::json p;
      const double L = m.design().L;
      for (int i = 0; i < profile_points_; ++i) {
        const double y = L * i / (profile_points_ - 1);
        p["y"].push_back(y);
        p["q_0"].push_back(m.q0(y));
        p["q_a"].push_back(m.qa(y, profile_u_));
      }
      p["U"] = profile_u_;
      p["S_tilde"] = m.StildeOfU(profile_u_);
      p["FT_FN"] = m.FTFNQuasiStatic(profile_u_);
      j["profile"] = p;
    }
  }

  void simulate(const ReducedModel& m, nlohmann::json& j) {
    ReducedDynamics dyn(m, dyn_);
    RunFile runfile;
    runfile.parameters = parameterAttributes(*reg_);
    runfile.parameters["model"] = std::string("reduced-1d");
    runfile.parameters["kappa"] = m.kappa();
    runfile.parameter_units = parameterUnits(*reg_);
    runfile.parameter_units["kappa"] = "-";
    const bool tty = isatty(STDERR_FILENO) && !json_ && !quietLog();
    auto last = std::chrono::steady_clock::now();
    auto progress = [&](const Sample& s, const StickSlipAnalysis& a) {
      if (!tty) return;
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(250)) return;
      last = now;
      std::fprintf(stderr, "\r  U/L = %.3e  cycles = %d  F_T/F_N = %.4f  S~ = %.3f   ",
                   s.U / m.design().L, a.cycles(), s.FT_FN, s.S_tilde);
    };
    std::function<void(const Sample&, double)> record;
    if (!out_.empty()) record = [&](const Sample& s, double dt) { runfile.addSample(s, dt); };
    const ReducedDynamicsResult res = dyn.run(record, progress);
    if (tty) std::fprintf(stderr, "\r%80s\r", "");
    const auto& a = dyn.analysis();
    nlohmann::json s;
    s["stop_reason"] = res.stop_reason;
    s["finished"] = res.finished;
    s["steps"] = res.steps;
    s["rejected"] = res.rejected;
    s["newton_iterations"] = res.newton_iterations;
    s["wall_s"] = res.wall_s;
    s["cycles"] = a.cycles();
    s["periodic"] = a.periodic();
    s["mu_M"] = a.muM() ? nlohmann::json(*a.muM()) : nlohmann::json(nullptr);
    s["S_c"] = a.Sc() ? nlohmann::json(*a.Sc()) : nlohmann::json(nullptr);
    for (const auto& e : a.events())
      s["events"].push_back({{"U", e.U}, {"mu_peak", e.mu_peak}, {"S_c", e.S_c},
                             {"S_onset", e.S_onset}, {"brp_count", e.brp_count}});
    j["simulation"] = s;
    if (!out_.empty()) {
      runfile.events = a.events();
      runfile.summary = {{"mu_M", a.muM().value_or(NAN)},
                         {"S_c", a.Sc().value_or(NAN)},
                         {"cycles", (long long)a.cycles()},
                         {"periodic", (long long)a.periodic()},
                         {"steps", (long long)res.steps},
                         {"rejected", (long long)res.rejected},
                         {"wall_s", res.wall_s},
                         {"stop_reason", res.stop_reason}};
      RowMatrix nodes = RowMatrix::Zero(dyn.y().size(), 3);
      nodes.col(1) = dyn.y();
      IndexMatrix cells(dyn.y().size() - 1, 2);
      for (int e = 0; e < cells.rows(); ++e) cells.row(e) << e, e + 1;
      runfile.setMesh(nodes, cells, "Polyline");
      FieldSnapshot snap;
      snap.t = dyn.t();
      snap.U = dyn.q()[0];
      snap.point_data["q"] = dyn.q();
      snap.point_data["v"] = dyn.v();
      runfile.addSnapshot(snap);
      runfile.write(out_);
      s["out"] = out_;
      j["simulation"]["out"] = out_;
    }
  }

  void printText(const nlohmann::json& j) const {
    auto num = [](const nlohmann::json& v) { return v.is_null() ? std::string("-") : v.dump(); };
    std::printf("reduced model (alpha = %g)\n", j["alpha"].get<double>());
    std::printf("  kappa            %.6g\n", j["kappa"].get<double>());
    std::printf("  E1, eta_t        %.6g, %.6g\n", j["E1"].get<double>(), j["eta_t"].get<double>());
    std::printf("  S_c* (exact)     %.6g\n", j["S_c_star"].get<double>());
    std::printf("  S_c  (approx)    %.6g\n", j["S_c_approx"].get<double>());
    std::printf("  S_c              %.6g\n", j["S_c"].get<double>());
    std::printf("  mu_M             %.6g   (approx %.6g)\n", j["mu_M"].get<double>(),
                j["mu_M_approx"].get<double>());
    std::printf("  U at S_c         %.6g\n", j["U_c"].get<double>());
    const auto& st = j["stability"];
    std::printf("  mode 1 at S~ = %.4g: lambda_1 = %.4g %+.4gi (%s)\n", st["S_tilde"].get<double>(),
                st["lambda_1"][0].get<double>(), st["lambda_1"][1].get<double>(),
                st["mode_1"].get<std::string>().c_str());
    if (j.contains("target")) {
      const auto& t = j["target"];
      std::printf("  target mu_M %.6g needs kappa = %.6g (reachable %.6g..%.6g):\n"
                  "    phi = %.6g with d >= %.6g, or phi = %.6g with d = %.6g\n",
                  t["mu_M"].get<double>(), t["kappa"].get<double>(),
                  t["reachable"][0].get<double>(), t["reachable"][1].get<double>(),
                  t["deep_design"]["phi"].get<double>(), t["deep_design"]["depth_min"].get<double>(),
                  t["wide_design"]["phi"].get<double>(), t["wide_design"]["depth"].get<double>());
    }
    if (j.contains("profile")) {
      std::printf("  profile at U = %g (S~ = %.4g):\n     y            q_0            q_a\n",
                  j["profile"]["U"].get<double>(), j["profile"]["S_tilde"].get<double>());
      for (std::size_t i = 0; i < j["profile"]["y"].size(); ++i)
        std::printf("  %10.5g  %13.6g  %13.6g\n", j["profile"]["y"][i].get<double>(),
                    j["profile"]["q_0"][i].get<double>(), j["profile"]["q_a"][i].get<double>());
    }
    if (j.contains("simulation")) {
      const auto& s = j["simulation"];
      std::printf("1D reduced dynamics: %s after %s steps (%s rejected), %.3f s\n",
                  s["stop_reason"].get<std::string>().c_str(), num(s["steps"]).c_str(),
                  num(s["rejected"]).c_str(), s["wall_s"].get<double>());
      std::printf("  cycles %d, periodic %s, mu_M %s, S_c %s\n", s["cycles"].get<int>(),
                  s["periodic"].get<bool>() ? "yes" : "no", num(s["mu_M"]).c_str(),
                  num(s["S_c"]).c_str());
      if (s.contains("events"))
        for (const auto& e : s["events"])
          std::printf("    bulk slip at U = %.5g: mu_peak %.5f, S_c %.4f (BRP peaks %d)\n",
                      e["U"].get<double>(), e["mu_peak"].get<double>(), e["S_c"].get<double>(),
                      e["brp_count"].get<int>());
      if (s.contains("out")) std::printf("  run file: %s\n", s["out"].get<std::string>().c_str());
    }
  }

  std::unique_ptr<ParamRegistry> reg_;
  Material material_;
  Friction friction_;
  Loading loading_;
  DesignInput design_;
  double alpha_ = 0.2;
  double s_eval_ = 0.5;
  double profile_u_ = 0;
  int profile_points_ = 11;
  double target_mu_ = 0, phi_max_ = 0.75, target_kappa_ = 0;
  std::vector<double> target_range_;
  bool json_ = false;
  bool simulate_ = false;
  std::string out_;
  std::string start_ = "q0";
  ReducedDynamicsOptions dyn_;
};

}  // namespace

std::unique_ptr<Command> makeTheoryCommand() { return std::make_unique<TheoryCommand>(); }

}  // namespace groove::app
