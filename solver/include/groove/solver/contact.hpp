#pragma once
// The contact face, node by node (uguca/Akantu split-node style): the contact
// computes the force that keeps a node closed; the friction on it is the law's node
// problem (FrictionLaw::solveNode). Used by the explicit integrator.
#include "groove/core/physics.hpp"

namespace groove {

/// Normal contact of a node at height u_z with predicted velocity vz_star over a
/// step dt (mass m): closed if it would penetrate z = 0, then the velocity lands
/// it exactly on z = 0 and the substrate pushes with f_z >= 0; else open, f_z = 0.
struct NormalContact {
  double v_z, f_z;
  bool closed;
};
NormalContact normalContact(double u_z, double vz_star, double dt, double m);
/// Bilateral contact: the node is always landed on z = 0; f_z takes either sign.
NormalContact heldContact(double u_z, double vz_star, double dt, double m);

}  // namespace groove
