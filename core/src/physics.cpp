#include "groove/core/physics.hpp"

#include <cmath>
#include <sstream>

#include "groove/core/parameter.hpp"

namespace groove {

double Material::waveSpeed() const { return std::sqrt(E / rho); }

void Material::validate() const {
  require("E", E, positive());
  require("nu", nu, openInterval(-1.0, 0.5));
  require("rho", rho, positive());
  require("eta1", eta1, positive());
  require("eta2", std::isfinite(eta2) && eta2 > -eta1 / 3.0,
          "eta2 = " + std::to_string(eta2) + " must exceed -eta1 / 3 = " + std::to_string(-eta1 / 3.0));
}

void Friction::validate() const {
  require("mu-k", mu_k, positive());
  require("mu-s", std::isfinite(mu_s) && mu_s > mu_k,
          "mu-s = " + std::to_string(mu_s) + " must exceed mu-k = " + std::to_string(mu_k));
  require("ve", ve, positive());
  require("vc", std::isfinite(vc) && vc > ve,
          "vc = " + std::to_string(vc) + " must exceed ve = " + std::to_string(ve));
}

void Loading::validate() const {
  require("pext", pext, positive());
  require("V", V, positive());
}

}  // namespace groove
