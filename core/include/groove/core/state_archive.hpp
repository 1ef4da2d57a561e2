#pragma once
// StateArchive: the whole state of a run between two steps, as named scalars,
// strings and arrays. Integrators, the stick-slip analysis and the run record save
// into it and load from it; checkpoint.hpp writes it to a file and reads it back,
// bit for bit, so a resumed run continues exactly where the saved one was.
#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "groove/core/attributes.hpp"

namespace groove {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StateArchive {
 public:
  void put(const std::string& name, double x) { scalars_[name] = x; }
  void put(const std::string& name, long long x) { scalars_[name] = x; }
  void put(const std::string& name, const std::string& s) { scalars_[name] = s; }
  void put(const std::string& name, const std::vector<double>& x) { arrays_[name] = x; }
  void put(const std::string& name, const Eigen::VectorXd& x) {
    arrays_[name].assign(x.data(), x.data() + x.size());
  }
  /// Any dense matrix, stored column by column with its shape.
  template <typename M>
  void putMatrix(const std::string& name, const M& m) {
    put(name + ".rows", (long long)m.rows());
    put(name + ".cols", (long long)m.cols());
    std::vector<double>& a = arrays_[name];
    a.resize(std::size_t(m.size()));
    for (Eigen::Index j = 0, k = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) a[std::size_t(k++)] = m(i, j);
  }

  /// Readers throw std::runtime_error naming the entry when it is missing or of
  /// another kind (a checkpoint of another code version, say).
  double real(const std::string& name) const;
  long long integer(const std::string& name) const;
  std::string text(const std::string& name) const;
  const std::vector<double>& array(const std::string& name) const;
  Eigen::VectorXd vector(const std::string& name, Eigen::Index size = -1) const;
  template <typename M>
  void getMatrix(const std::string& name, M& m) const {
    const auto& a = array(name);
    m.resize(integer(name + ".rows"), integer(name + ".cols"));
    if (std::size_t(m.size()) != a.size()) throw std::runtime_error("checkpoint: " + name + " has the wrong size");
    for (Eigen::Index j = 0, k = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = a[std::size_t(k++)];
  }
  bool has(const std::string& name) const { return scalars_.count(name) || arrays_.count(name); }

  AttributeMap parameters;  ///< the run's resolved inputs, to check a resume against

  void put(const std::string& name, const Attribute& x) { scalars_[name] = x; }
  /// Every entry, for the checkpoint file (checkpoint.hpp).
  const std::map<std::string, Attribute>& scalars() const { return scalars_; }
  const std::map<std::string, std::vector<double>>& arrays() const { return arrays_; }

 private:
  std::map<std::string, Attribute> scalars_;
  std::map<std::string, std::vector<double>> arrays_;
};

}  // namespace groove
