#include "groove/solver/energies.hpp"

#include <algorithm>
#include <cmath>

#include "groove/core/state_archive.hpp"

namespace groove {

double Energies::relativeResidual() const {
  return std::abs(residual()) / std::max(std::abs(plate_work), 1e-300);
}

void Energies::save(StateArchive& a, const std::string& p) const {
  a.put(p + "kinetic", kinetic);
  a.put(p + "elastic", elastic);
  a.put(p + "viscous", viscous);
  a.put(p + "friction", friction);
  a.put(p + "plate_work", plate_work);
  a.put(p + "pressure_work", pressure_work);
  a.put(p + "contact_work", contact_work);
  a.put(p + "initial", initial);
}

void Energies::load(const StateArchive& a, const std::string& p) {
  kinetic = a.real(p + "kinetic");
  elastic = a.real(p + "elastic");
  viscous = a.real(p + "viscous");
  friction = a.real(p + "friction");
  plate_work = a.real(p + "plate_work");
  pressure_work = a.real(p + "pressure_work");
  contact_work = a.real(p + "contact_work");
  initial = a.real(p + "initial");
}

}  // namespace groove
