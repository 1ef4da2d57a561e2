#pragma once
// StateArchive: the whole state of a run between two steps, as named scalars,
// strings and arrays, and its HDF5 checkpoint file:
//   /parameters  attributes: the resolved inputs of the run (as in the run file)
//   /state       attributes: scalars and strings; datasets: arrays (flat, double)
// The file is written under a temporary name and renamed, so a reader (or a
// resume after SIGKILL) only ever sees a complete checkpoint. Every value is
// stored bit for bit: a resumed run continues exactly where the saved one was.
#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "groove/solver/run_file.hpp"

namespace groove {

/// A checkpoint that does not fit the run it is loaded into (another mesh, another
/// integrator, a missing entry).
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

  /// Atomic write (temporary name, then rename). Throws ParameterError("checkpoint", ...)
  /// when the location is not writable.
  void write(const std::string& path) const;
  /// Throws ParameterError(parameter, ...) when path is not a groove checkpoint.
  static StateArchive read(const std::string& path, const std::string& parameter = "resume");

 private:
  std::map<std::string, Attribute> scalars_;
  std::map<std::string, std::vector<double>> arrays_;
};

}  // namespace groove
