#include "groove/solver/block.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "groove/solver/fem/assembly.hpp"

namespace groove {

namespace {
std::vector<int> nodesOf(const Mesh& mesh, const char* group) {
  std::vector<int> n;
  const auto it = mesh.faces.find(group);
  if (it == mesh.faces.end()) return n;
  for (int r = 0; r < it->second.rows(); ++r)
    for (int c = 0; c < 3; ++c) n.push_back(it->second(r, c));
  std::sort(n.begin(), n.end());
  n.erase(std::unique(n.begin(), n.end()), n.end());
  return n;
}
}  // namespace

BlockModel::BlockModel(Mesh mesh, const GrooveDesign& design, const Material& material,
                       const Friction& friction, const Loading& loading,
                       std::shared_ptr<const FrictionLaw> law)
    : mesh_(std::move(mesh)),
      design_(design),
      loading_(loading),
      law_(law ? std::move(law) : std::make_shared<VelocityWeakeningLaw>(friction)),
      bulk_(mesh_, material) {
  friction.validate();
  loading.validate();
  mass_ = bulk_.lumpedMass();
  f_p_ = fem::pressureLoad(mesh_, group::top, loading.pext);

  // Contact face: tributary area A/3 of each triangle to each of its vertices.
  const TriArray& tri = mesh_.faces.at(group::contact);
  contact_.nodes = nodesOf(mesh_, group::contact);
  std::vector<int> index(mesh_.numNodes(), -1);
  for (std::size_t i = 0; i < contact_.nodes.size(); ++i) index[contact_.nodes[i]] = int(i);
  contact_.area = Eigen::VectorXd::Zero(contact_.nodes.size());
  for (int r = 0; r < tri.rows(); ++r) {
    const Eigen::Vector3d a = mesh_.nodes.row(tri(r, 0)), b = mesh_.nodes.row(tri(r, 1)),
                          c = mesh_.nodes.row(tri(r, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) contact_.area[index[tri(r, k)]] += A / 3.0;
  }
  contact_.total_area = contact_.area.sum();
  if (contact_.nodes.empty()) throw std::invalid_argument("mesh has no contact face");

  plate_ = nodesOf(mesh_, group::plate);
  symmetry_ = nodesOf(mesh_, group::symmetry);
  if (plate_.empty()) throw std::invalid_argument("mesh has no plate face");
  mask_.assign(numDofs(), DofConstraint::Free);
  for (int n : plate_) mask_[3 * n + 1] = DofConstraint::Plate;
  for (int n : symmetry_) mask_[3 * n + 0] = DofConstraint::Symmetry;
}

Sample BlockModel::observe(double t, double U, double plate_force, const Eigen::VectorXd& v) const {
  Sample s;
  s.t = t;
  s.U = U;
  s.FT_FN = plate_force * reportFactor() / normalForce();
  double slip = 0, vmax = 0;
  const double threshold = slipThreshold();
  for (std::size_t i = 0; i < contact_.nodes.size(); ++i) {
    const int n = contact_.nodes[i];
    const double vt = std::hypot(v[3 * n], v[3 * n + 1]);
    if (vt > threshold) slip += contact_.area[i];
    vmax = std::max(vmax, vt);
  }
  s.S_tilde = std::min(1.0, slip / contact_.total_area);
  s.v_max = vmax;
  return s;
}

double BlockModel::kineticEnergy(const Eigen::VectorXd& v) const {
  return reportFactor() * 0.5 * v.cwiseProduct(v).dot(mass_);
}

double BlockModel::elasticEnergy(const Eigen::VectorXd& u) const {
  return reportFactor() * bulk_.elasticEnergy(u);
}

}  // namespace groove
