#pragma once
// The contact face, node by node (uguca/Akantu split-node style): the contact
// computes the force that keeps a node closed or stuck, the friction law gives
// the strength, and the force is capped at it. Used by the explicit integrator;
// each function is one branch table, tested branch by branch.
#include "groove/solver/physics.hpp"

namespace groove {

/// Normal contact of a node at height u_z with predicted velocity vz_star over a
/// step dt (mass m): closed if it would penetrate z = 0, then the velocity lands
/// it exactly on z = 0 and the substrate pushes with f_z >= 0; else open, f_z = 0.
struct NormalContact {
  double v_z, f_z;
  bool closed;
};
NormalContact normalContact(double u_z, double vz_star, double dt, double m);

/// Friction on a node with normal force f_z: the slip speed s >= 0 that solves
/// m (s - s_star) / dt = -mu(s) f_z along the predicted tangential velocity of
/// speed s_star. k = dt f_z / m is the velocity change per unit mu. The law is
/// piecewise linear, so each branch is solved in closed form:
///   static     s = s_star / (1 + k mu_S / v_e)                  if s <= v_e
///   weakening  s = (s_star - k mu_S) / (1 - k (mu_S - mu_K)/v_c)  if v_e < s < v_c
///   kinetic    s = s_star - k mu_K                              if s >= v_c
/// and where mu jumps by (mu_S - mu_K) v_e / v_c at v_e and no branch solves it,
/// the node sits at s = v_e (the set-valued bound).
enum class FrictionBranch { None, Static, Weakening, Kinetic, Jump };
struct FrictionSolve {
  double s;
  FrictionBranch branch;
};
FrictionSolve solveFriction(double s_star, double k, const Friction& f);

}  // namespace groove
