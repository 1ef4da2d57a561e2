#include "groove/solver/contact.hpp"

namespace groove {

NormalContact normalContact(double u_z, double vz_star, double dt, double m) {
  if (u_z + dt * vz_star < 0) {
    const double v = -u_z / dt;
    return {v, m * (v - vz_star) / dt, true};
  }
  return {vz_star, 0.0, false};
}

NormalContact heldContact(double u_z, double vz_star, double dt, double m) {
  const double v = -u_z / dt;
  return {v, m * (v - vz_star) / dt, true};
}

}  // namespace groove
