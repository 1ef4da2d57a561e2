#pragma once
// Energies: the energy flows of a run, which every integrator accounts for and the
// run file reports.
#include <string>

namespace groove {

class StateArchive;

/// Energy flows since the start of the push (whole block). The balance
/// kinetic + elastic + viscous + friction - plate - pressure - contact - initial = 0
/// holds up to the time discretisation.
struct Energies {
  double kinetic = 0, elastic = 0, viscous = 0, friction = 0;
  double plate_work = 0, pressure_work = 0, contact_work = 0, initial = 0;
  double residual() const {
    return kinetic + elastic + viscous + friction - plate_work - pressure_work - contact_work -
           initial;
  }
  /// |residual| relative to the energy that flowed in through the plate.
  double relativeResidual() const;
  void save(StateArchive& a, const std::string& prefix) const;
  void load(const StateArchive& a, const std::string& prefix);
};

}  // namespace groove
