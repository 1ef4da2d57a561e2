#pragma once
// RunFile: the HDF5 run file (schema version 2, docs/run-file.md), readable by
// h5py, with an XDMF companion that ParaView opens.
//   /@schema_version      integer, kRunFileSchema
//   /parameters           attributes: every resolved input and the code version;
//   /parameters/units     attributes: the unit of each real-valued input
//   /timeseries/{t,U,FT_FN,S_tilde,v_max,dt}               each with a `units` attribute
//   /events/{t_onset,U,mu_peak,U_peak,S_c,S_onset,S_brp_max,brp_count}   one row per bulk slip
//   /summary, /summary/units   mu_M, S_c, cycles, periodic, steps, wall_s, ...
//   /mesh/{nodes,cells}   and /fields/<k>/<name> snapshots when asked for
// Keys use underscores, strings are UTF-8 variable-length, counts are integers.
// The file is assembled in memory and written under a temporary name that is
// renamed when complete, so a reader never sees a half-written run file.
#include <Eigen/Core>
#include <cmath>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "groove/core/attributes.hpp"
#include "groove/core/stick_slip.hpp"

namespace groove {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IndexMatrix = Eigen::Matrix<long long, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The layout this code writes; files without /@schema_version are version 1
/// (hyphenated keys, fixed-length strings, brp_count as float, index as attributes).
inline constexpr long long kRunFileSchema = 2;

class StateArchive;

struct FieldSnapshot {
  double t = 0, U = 0;
  std::map<std::string, RowMatrix> point_data;  ///< one row per mesh node
};

class RunFile {
 public:
  AttributeMap parameters;
  UnitMap parameter_units;  ///< /parameters/units (entries of the caller's choice)
  AttributeMap summary;     ///< its units: summaryUnit() of each real-valued entry
  std::vector<BulkSlip> events;

  void addSample(const Sample& s, double dt);
  std::size_t numSamples() const { return t_.size(); }

  /// Mesh for /mesh and the XDMF: nodes (n x 3) and cells; xdmf_topology is the
  /// XDMF name of the cell type ("Polyline" with 2 nodes per cell, "Tetrahedron").
  void setMesh(RowMatrix nodes, IndexMatrix cells, std::string xdmf_topology);
  void addSnapshot(FieldSnapshot snap) { snapshots_.push_back(std::move(snap)); }
  /// Writes the mesh and the fields mirrored about the plane x = x_plane (the half
  /// model's symmetry face): the image of every node off the plane, x -> 2 x_plane - x,
  /// with the x component of vector fields negated. The state kept for checkpoints
  /// stays the half model's.
  void mirrorAbout(double x_plane) { mirror_plane_ = x_plane; }
  /// The samples and snapshots gathered so far, for checkpoints.
  void save(StateArchive& a) const;
  void load(const StateArchive& a);

  /// Writes path (and path with .xdmf when a mesh was set) atomically. Throws
  /// ParameterError("out", ...) when the location is not writable.
  void write(const std::string& path) const;

 private:
  std::vector<double> t_, U_, FT_FN_, S_, vmax_, dt_;
  RowMatrix nodes_;
  IndexMatrix cells_;
  std::string topology_;
  std::vector<FieldSnapshot> snapshots_;
  double mirror_plane_ = NAN;  ///< NaN: written as solved
};

/// The unit of a /summary entry groove writes ("" for counts, strings and unknown names).
std::string summaryUnit(const std::string& key);

/// A table of equal-length columns (the sweep index's /cases).
using Column = std::variant<std::vector<double>, std::vector<long long>, std::vector<std::string>>;
struct Table {
  std::map<std::string, Column> columns;
  UnitMap units;  ///< written as each column's `units` attribute
};
/// Writes an HDF5 table file atomically: /@schema_version, /parameters (attributes) and
/// /<group>/<column> one 1-D dataset per column, all of one length.
void writeTableFile(const std::string& path, const AttributeMap& parameters, const std::string& group,
                    const Table& table);

/// Minimal readers, for tests and for tools that consume run files.
std::vector<double> readDataset(const std::string& path, const std::string& dataset);
Attribute readAttribute(const std::string& path, const std::string& object,
                        const std::string& name);
/// Throws ParameterError(parameter, ...) unless path is an HDF5 file written by groove.
void checkRunFile(const std::string& path, const std::string& parameter);
/// /@schema_version of a groove file (1 when it has none). Throws ParameterError(parameter)
/// when it is not an integer.
long long runFileSchema(const std::string& path, const std::string& parameter);

}  // namespace groove
