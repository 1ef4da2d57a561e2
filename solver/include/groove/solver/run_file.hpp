#pragma once
// RunFile: the HDF5 run file of DESIGN.md section 5, readable by h5py, with an
// XDMF companion that ParaView opens.
//   /parameters           attributes: every resolved input and the code version
//   /timeseries/{t,U,FT_FN,S_tilde,v_max,dt}
//   /events/{t_onset,U,mu_peak,U_peak,S_c,S_onset,brp_count}   one row per bulk slip
//   /summary              attributes mu_M, S_c, cycles, periodic, steps, wall_s, ...
//   /mesh/{nodes,cells}   and /fields/<name>/<k> snapshots when asked for
// The file is assembled in memory and written under a temporary name that is
// renamed when complete, so a reader never sees a half-written run file.
#include <Eigen/Core>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "groove/solver/stick_slip.hpp"

namespace groove {

using Attribute = std::variant<double, long long, std::string>;
using AttributeMap = std::map<std::string, Attribute>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IndexMatrix = Eigen::Matrix<long long, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class StateArchive;

struct FieldSnapshot {
  double t = 0, U = 0;
  std::map<std::string, RowMatrix> point_data;  ///< one row per mesh node
};

class RunFile {
 public:
  AttributeMap parameters;
  AttributeMap summary;
  std::vector<BulkSlip> events;

  void addSample(const Sample& s, double dt);
  std::size_t numSamples() const { return t_.size(); }

  /// Mesh for /mesh and the XDMF: nodes (n x 3) and cells; xdmf_topology is the
  /// XDMF name of the cell type ("Polyline" with 2 nodes per cell, "Tetrahedron").
  void setMesh(RowMatrix nodes, IndexMatrix cells, std::string xdmf_topology);
  void addSnapshot(FieldSnapshot snap) { snapshots_.push_back(std::move(snap)); }
  /// The samples and snapshots gathered so far, for checkpoints.
  void save(StateArchive& a) const;
  void load(const StateArchive& a);

  /// Writes path (and path with .xdmf when a mesh was set) atomically. Throws
  /// ParameterError("out", ...) when the location is not writable.
  void write(const std::string& path) const;

 private:
  void writeXdmf(const std::string& h5_path, const std::string& xdmf_path) const;

  std::vector<double> t_, U_, FT_FN_, S_, vmax_, dt_;
  RowMatrix nodes_;
  IndexMatrix cells_;
  std::string topology_;
  std::vector<FieldSnapshot> snapshots_;
};

/// Minimal readers, for tests and for tools that consume run files.
std::vector<double> readDataset(const std::string& path, const std::string& dataset);
Attribute readAttribute(const std::string& path, const std::string& object,
                        const std::string& name);
/// Throws ParameterError(parameter, ...) unless path is an HDF5 file written by groove.
void checkRunFile(const std::string& path, const std::string& parameter);

}  // namespace groove
