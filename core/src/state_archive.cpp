#include "groove/core/state_archive.hpp"

namespace groove {

double StateArchive::real(const std::string& name) const {
  auto it = scalars_.find(name);
  if (it == scalars_.end() || !std::holds_alternative<double>(it->second))
    throw std::runtime_error("checkpoint: no real value '" + name + "'");
  return std::get<double>(it->second);
}

long long StateArchive::integer(const std::string& name) const {
  auto it = scalars_.find(name);
  if (it == scalars_.end() || !std::holds_alternative<long long>(it->second))
    throw std::runtime_error("checkpoint: no integer value '" + name + "'");
  return std::get<long long>(it->second);
}

std::string StateArchive::text(const std::string& name) const {
  auto it = scalars_.find(name);
  if (it == scalars_.end() || !std::holds_alternative<std::string>(it->second))
    throw std::runtime_error("checkpoint: no text value '" + name + "'");
  return std::get<std::string>(it->second);
}

const std::vector<double>& StateArchive::array(const std::string& name) const {
  auto it = arrays_.find(name);
  if (it == arrays_.end()) throw std::runtime_error("checkpoint: no array '" + name + "'");
  return it->second;
}

Eigen::VectorXd StateArchive::vector(const std::string& name, Eigen::Index size) const {
  const auto& a = array(name);
  if (size >= 0 && Eigen::Index(a.size()) != size)
    throw std::runtime_error("checkpoint: '" + name + "' has " + std::to_string(a.size()) +
                             " entries, the model " + std::to_string(size));
  return Eigen::Map<const Eigen::VectorXd>(a.data(), Eigen::Index(a.size()));
}

}  // namespace groove
