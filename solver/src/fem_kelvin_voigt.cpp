#include "groove/solver/fem/kelvin_voigt.hpp"

#include <stdexcept>

namespace groove::fem {

namespace {
const Material& validated(const Material& m) {
  m.validate();
  return m;
}

// Displacement gradient H_ij = du_i/dx_j of element e from the dofval u.
inline Eigen::Matrix3d gradient(const Tet4Mesh& g, int e, const double* u) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  const Tet4Grad& G = g.grad(e);
  for (int a = 0; a < 4; ++a) {
    const double* ua = u + 3 * g.tets()(e, a);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) H(i, j) += ua[i] * G(a, j);
  }
  return H;
}
}  // namespace

KelvinVoigt::KelvinVoigt(const Mesh& mesh, const Material& material)
    : material_(validated(material)), geometry_(mesh) {}

SparseMatrix KelvinVoigt::stiffness() const { return geometry_.assemble(Isotropic::elastic(material_)); }
SparseMatrix KelvinVoigt::viscosity() const { return geometry_.assemble(Isotropic::viscous(material_)); }

Eigen::VectorXd KelvinVoigt::lumpedMass() const {
  Eigen::VectorXd m(numDofs());
  const int nn = numNodes();
#pragma omp parallel for schedule(static)
  for (int n = 0; n < nn; ++n) {
    double s = 0.0;
    for (int k = geometry_.incidenceBegin(n); k < geometry_.incidenceBegin(n + 1); ++k)
      s += geometry_.volume(geometry_.incidenceElement(k));
    m.segment<3>(3 * n).setConstant(material_.rho * s / 4.0);
  }
  return m;
}

void KelvinVoigt::internalForce(const Eigen::VectorXd& u, const Eigen::VectorXd& v, Eigen::VectorXd& f) const {
  if (u.size() != numDofs() || v.size() != numDofs())
    throw std::invalid_argument("KelvinVoigt::internalForce: u and v must have 3 N entries");
  const int ne = numElements(), nn = numNodes();
  stress_.resize(6 * static_cast<size_t>(ne));
  f.resize(numDofs());
  const Isotropic el = Isotropic::elastic(material_), vi = Isotropic::viscous(material_);
  const double* up = u.data();
  const double* vp = v.data();
  double* s = stress_.data();
  double* fp = f.data();
#pragma omp parallel
  {
    // Pass 1: V sigma per element, Voigt order xx yy zz yz xz xy.
#pragma omp for schedule(static)
    for (int e = 0; e < ne; ++e) {
      const Eigen::Matrix3d Hu = gradient(geometry_, e, up);
      const Eigen::Matrix3d Hv = gradient(geometry_, e, vp);
      const double V = geometry_.volume(e);
      const double pe = V * (el.lambda * Hu.trace() + vi.lambda * Hv.trace());
      const double a = 0.5 * V * el.two_mu, b = 0.5 * V * vi.two_mu;  // on H + H^T
      double* se = s + 6 * static_cast<size_t>(e);
      se[0] = pe + 2.0 * (a * Hu(0, 0) + b * Hv(0, 0));
      se[1] = pe + 2.0 * (a * Hu(1, 1) + b * Hv(1, 1));
      se[2] = pe + 2.0 * (a * Hu(2, 2) + b * Hv(2, 2));
      se[3] = a * (Hu(1, 2) + Hu(2, 1)) + b * (Hv(1, 2) + Hv(2, 1));
      se[4] = a * (Hu(0, 2) + Hu(2, 0)) + b * (Hv(0, 2) + Hv(2, 0));
      se[5] = a * (Hu(0, 1) + Hu(1, 0)) + b * (Hv(0, 1) + Hv(1, 0));
    }
    // Pass 2 (after the implicit barrier): f_n = sum V sigma_e g_a over incidences.
#pragma omp for schedule(static)
    for (int n = 0; n < nn; ++n) {
      double fx = 0.0, fy = 0.0, fz = 0.0;
      for (int k = geometry_.incidenceBegin(n); k < geometry_.incidenceBegin(n + 1); ++k) {
        const int e = geometry_.incidenceElement(k);
        const double* se = s + 6 * static_cast<size_t>(e);
        const auto g = geometry_.grad(e).row(geometry_.incidenceLocal(k));
        fx += se[0] * g(0) + se[5] * g(1) + se[4] * g(2);
        fy += se[5] * g(0) + se[1] * g(1) + se[3] * g(2);
        fz += se[4] * g(0) + se[3] * g(1) + se[2] * g(2);
      }
      fp[3 * n] = fx;
      fp[3 * n + 1] = fy;
      fp[3 * n + 2] = fz;
    }
  }
}

Eigen::VectorXd KelvinVoigt::InternalForce(const Eigen::VectorXd& u, const Eigen::VectorXd& v) const {
  Eigen::VectorXd f;
  internalForce(u, v, f);
  return f;
}

double KelvinVoigt::quadratic(const Eigen::VectorXd& u, const Isotropic& law) const {
  if (u.size() != numDofs()) throw std::invalid_argument("KelvinVoigt: a dofval must have 3 N entries");
  const int ne = numElements();
  double sum = 0.0;
  // eps : sigma V = V (two_mu eps:eps + lambda tr(eps)^2)
#pragma omp parallel for schedule(static) reduction(+ : sum)
  for (int e = 0; e < ne; ++e) {
    const Eigen::Matrix3d H = gradient(geometry_, e, u.data());
    const Eigen::Matrix3d eps = 0.5 * (H + H.transpose());
    sum += geometry_.volume(e) * (law.two_mu * eps.squaredNorm() + law.lambda * eps.trace() * eps.trace());
  }
  return sum;
}

double KelvinVoigt::elasticEnergy(const Eigen::VectorXd& u) const {
  return 0.5 * quadratic(u, Isotropic::elastic(material_));
}

double KelvinVoigt::dissipationRate(const Eigen::VectorXd& v) const {
  return quadratic(v, Isotropic::viscous(material_));
}

}  // namespace groove::fem
