#include "groove/solver/physics.hpp"

#include <cmath>
#include <sstream>

#include "groove/geometry/parameter.hpp"

namespace groove {

double Material::waveSpeed() const { return std::sqrt(E / rho); }

void Material::validate() const {
  require("E", E, positive());
  require("nu", nu, openInterval(-1.0, 0.5));
  require("rho", rho, positive());
  require("eta1", eta1, positive());
  require("eta2", eta2, openInterval(-eta1 / 3.0, INFINITY));
}

void Friction::validate() const {
  require("mu-k", mu_k, positive());
  require("mu-s", mu_s, openInterval(mu_k, INFINITY));
  require("ve", ve, positive());
  require("vc", vc, openInterval(ve, INFINITY));
}

void Loading::validate() const {
  require("pext", pext, positive());
  require("V", V, positive());
}

}  // namespace groove
