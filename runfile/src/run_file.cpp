#include "groove/runfile/run_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "groove/core/parameter.hpp"
#include "groove/runfile/checkpoint.hpp"

namespace groove {

namespace {

// RAII for HDF5 identifiers; H5E printing is silenced so failures surface as
// exceptions with our own messages.
struct Id {
  hid_t id;
  herr_t (*close)(hid_t);
  Id(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(i), close(c) {
    if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  ~Id() { close(id); }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id; }
};

void quietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// Object creation properties without modification times: the same run gives the
// same bytes (HDF5 stamps every object with its creation time by default).
// Made once (thread-safe statics: concurrent runs write their files side by side).
hid_t untimed(hid_t cls) {
  auto make = [](hid_t c) {
    const hid_t p = H5Pcreate(c);
    H5Pset_obj_track_times(p, false);
    return p;
  };
  static const hid_t group = make(H5P_GROUP_CREATE), dataset = make(H5P_DATASET_CREATE);
  return cls == H5P_GROUP_CREATE ? group : dataset;
}

// Strings as UTF-8 variable-length (h5py reads them as str, not bytes).
hid_t utf8Type() {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  return type;
}

void writeAttribute(hid_t obj, const std::string& name, const Attribute& a) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space");
  if (std::holds_alternative<std::string>(a)) {
    Id type(utf8Type(), H5Tclose, "make string type");
    Id attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
            "create attribute " + name);
    const char* text = std::get<std::string>(a).c_str();
    H5Awrite(attr, type, &text);
    return;
  }
  const bool is_int = std::holds_alternative<long long>(a);
  const hid_t type = is_int ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE;
  Id attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
          "create attribute " + name);
  if (is_int)
    H5Awrite(attr, type, &std::get<long long>(a));
  else
    H5Awrite(attr, type, &std::get<double>(a));
}

Id makeGroup(hid_t loc, const std::string& name) {
  return Id(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, untimed(H5P_GROUP_CREATE), H5P_DEFAULT),
            H5Gclose, "create group " + name);
}

// An attribute group; with units, their strings in its subgroup `units` under the
// same names (only for entries that have one).
void writeAttributes(hid_t file, const std::string& group, const AttributeMap& m,
                     const UnitMap* units = nullptr) {
  Id g = makeGroup(file, group);
  for (const auto& [k, v] : m) writeAttribute(g, k, v);
  if (!units) return;
  Id u = makeGroup(g, "units");
  for (const auto& [k, unit] : *units)
    if (m.count(k) && !unit.empty()) writeAttribute(u, k, unit);
}

template <typename T>
void writeArray(hid_t loc, const std::string& name, const T* data, hsize_t rows, hsize_t cols,
                hid_t type, const std::string& units = "") {
  hsize_t dims[2] = {rows, cols};
  Id space(H5Screate_simple(cols == 0 ? 1 : 2, dims, nullptr), H5Sclose, "create space");
  Id dset(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, untimed(H5P_DATASET_CREATE),
                     H5P_DEFAULT),
          H5Dclose, "create dataset " + name);
  if (rows > 0) H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (!units.empty()) writeAttribute(dset, "units", units);
}

void writeVector(hid_t loc, const std::string& name, const std::vector<double>& v,
                 const std::string& units = "") {
  writeArray(loc, name, v.data(), v.size(), 0, H5T_NATIVE_DOUBLE, units);
}

void writeColumn(hid_t loc, const std::string& name, const Column& c, const std::string& units) {
  if (const auto* d = std::get_if<std::vector<double>>(&c)) return writeVector(loc, name, *d, units);
  if (const auto* i = std::get_if<std::vector<long long>>(&c))
    return writeArray(loc, name, i->data(), i->size(), 0, H5T_NATIVE_LLONG, units);
  const auto& s = std::get<std::vector<std::string>>(c);
  std::vector<const char*> text;
  for (const auto& x : s) text.push_back(x.c_str());
  Id type(utf8Type(), H5Tclose, "make string type");
  writeArray(loc, name, text.data(), text.size(), 0, type, units);
}

std::size_t columnSize(const Column& c) {
  return std::visit([](const auto& v) { return v.size(); }, c);
}

Attribute readAttr(hid_t attr) {
  Id type(H5Aget_type(attr), H5Tclose, "get type");
  switch (H5Tget_class(type)) {
    case H5T_INTEGER: {
      long long v;
      H5Aread(attr, H5T_NATIVE_LLONG, &v);
      return v;
    }
    case H5T_FLOAT: {
      double v;
      H5Aread(attr, H5T_NATIVE_DOUBLE, &v);
      return v;
    }
    default: {
      if (H5Tis_variable_str(type) > 0) {
        char* text = nullptr;
        if (H5Aread(attr, type, &text) < 0) throw std::runtime_error("HDF5: cannot read a string");
        std::string s = text ? text : "";
        H5free_memory(text);
        return s;
      }
      std::string s(H5Tget_size(type), '\0');  // schema version 1: fixed-length
      H5Aread(attr, type, s.data());
      s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
      return s;
    }
  }
}

// The mesh and snapshots as written: the half model's, or mirrored about x = plane
// (nodes on the plane, within round-off of the mesher's coordinates, are shared).
struct WrittenMesh {
  RowMatrix nodes;
  IndexMatrix cells;
  std::vector<FieldSnapshot> snapshots;
};

WrittenMesh mirrored(const RowMatrix& nodes, const IndexMatrix& cells,
                     const std::vector<FieldSnapshot>& snapshots, double plane) {
  const Eigen::Index n = nodes.rows();
  const double tol = 1e-9 * std::max(1.0, std::abs(plane));
  std::vector<Eigen::Index> image(static_cast<std::size_t>(n));
  Eigen::Index next = n;
  for (Eigen::Index v = 0; v < n; ++v)
    image[std::size_t(v)] = std::abs(nodes(v, 0) - plane) <= tol ? v : next++;
  WrittenMesh w;
  w.nodes.resize(next, 3);
  w.nodes.topRows(n) = nodes;
  for (Eigen::Index v = 0; v < n; ++v)
    if (image[std::size_t(v)] >= n)
      w.nodes.row(image[std::size_t(v)]) << 2 * plane - nodes(v, 0), nodes(v, 1), nodes(v, 2);
  // A reflection flips orientation: swapping two nodes of the image restores it.
  const Eigen::Index c = cells.rows(), k = cells.cols();
  w.cells.resize(2 * c, k);
  w.cells.topRows(c) = cells;
  for (Eigen::Index e = 0; e < c; ++e) {
    for (Eigen::Index j = 0; j < k; ++j) w.cells(c + e, j) = image[std::size_t(cells(e, j))];
    if (k >= 3) std::swap(w.cells(c + e, 1), w.cells(c + e, 2));
  }
  for (const auto& s : snapshots) {
    FieldSnapshot m{s.t, s.U, {}};
    for (const auto& [name, f] : s.point_data) {
      RowMatrix g(next, f.cols());
      g.topRows(n) = f;
      for (Eigen::Index v = 0; v < n; ++v)
        if (image[std::size_t(v)] >= n) {
          g.row(image[std::size_t(v)]) = f.row(v);
          if (f.cols() == 3) g(image[std::size_t(v)], 0) = -f(v, 0);  // vectors: x flips
        }
      m.point_data[name] = std::move(g);
    }
    w.snapshots.push_back(std::move(m));
  }
  return w;
}

// Units of the datasets groove writes (fields of either model).
std::string datasetUnit(const std::string& name) {
  static const std::map<std::string, std::string> u = {
      {"t", "time"}, {"U", "length"}, {"FT_FN", "-"}, {"S_tilde", "-"}, {"v_max", "velocity"},
      {"dt", "time"}, {"t_onset", "time"}, {"mu_peak", "-"}, {"U_peak", "length"}, {"S_c", "-"},
      {"S_onset", "-"}, {"S_brp_max", "-"}, {"nodes", "length"},
      {"displacement", "length"}, {"velocity", "velocity"}, {"acceleration", "length/time^2"},
      {"slip_velocity", "velocity"}, {"p", "pressure"}, {"sigma_f_over_p", "-"}, {"q", "length"},
      {"v", "velocity"}};
  auto it = u.find(name);
  return it == u.end() ? "" : it->second;
}

void writeXdmf(const std::string& h5_name, const std::string& xdmf_path, const WrittenMesh& w,
               const std::string& topology) {
  const std::string tmp = xdmf_path + ".part";
  {
    std::ofstream x(tmp);
    if (!x) throw ParameterError("out", "parameter 'out': cannot write '" + xdmf_path + "'");
    x.precision(17);  // snapshot times as stored in the run file, not to 6 digits
    const long long nn = w.nodes.rows(), nc = w.cells.rows(), npc = w.cells.cols();
    auto grid = [&](std::ostream& o, const FieldSnapshot* snap, std::size_t k) {
      o << "    <Grid Name=\"" << (snap ? "step" + std::to_string(k) : std::string("mesh"))
        << "\" GridType=\"Uniform\">\n";
      if (snap) o << "      <Time Value=\"" << snap->t << "\"/>\n";
      o << "      <Topology TopologyType=\"" << topology << "\" NumberOfElements=\"" << nc
        << "\" NodesPerElement=\"" << npc << "\">\n"
        << "        <DataItem Dimensions=\"" << nc << " " << npc
        << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5_name
        << ":/mesh/cells</DataItem>\n      </Topology>\n"
        << "      <Geometry GeometryType=\"XYZ\">\n        <DataItem Dimensions=\"" << nn
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name
        << ":/mesh/nodes</DataItem>\n      </Geometry>\n";
      if (snap)
        for (const auto& [name, m] : snap->point_data)
          o << "      <Attribute Name=\"" << name << "\" AttributeType=\""
            << (m.cols() == 1 ? "Scalar" : "Vector") << "\" Center=\"Node\">\n"
            << "        <DataItem Dimensions=\"" << m.rows() << " " << m.cols()
            << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name
            << ":/fields/" << k << "/" << name << "</DataItem>\n      </Attribute>\n";
      o << "    </Grid>\n";
    };
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
    if (w.snapshots.empty()) {
      grid(x, nullptr, 0);
    } else {
      x << "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
      for (std::size_t k = 0; k < w.snapshots.size(); ++k) grid(x, &w.snapshots[k], k);
      x << "  </Grid>\n";
    }
    x << "  </Domain>\n</Xdmf>\n";
  }
  std::filesystem::rename(tmp, xdmf_path);
}

// Creates path + ".part" for `fill` and renames it to path when complete.
template <typename F>
void writeAtomically(const std::string& path, const std::string& parameter, F&& fill) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw ParameterError(parameter, "parameter '" + parameter + "': directory '" + dir.string() +
                                        "' does not exist");
  const std::string tmp = path + ".part";
  {
    const hid_t raw = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (raw < 0)
      throw ParameterError(parameter, "parameter '" + parameter + "': cannot create '" + path +
                                          "' (not writable)");
    try {
      Id file(raw, H5Fclose, "create file");
      writeAttribute(file, "schema_version", kRunFileSchema);
      fill(hid_t(file));
    } catch (...) {
      std::remove(tmp.c_str());
      throw;
    }
  }
  fs::rename(tmp, target);
}

}  // namespace

std::string summaryUnit(const std::string& key) {
  static const std::map<std::string, std::string> u = {
      {"mu_M", "-"}, {"S_c", "-"}, {"wall_s", "s"}, {"energy_residual", "-"},
      {"energy_kinetic", "energy"}, {"energy_elastic", "energy"}, {"energy_viscous", "energy"},
      {"energy_friction", "energy"}, {"work_plate", "energy"}, {"work_pressure", "energy"},
      {"work_contact", "energy"}, {"dt", "time"}, {"relaxation_FT_FN", "-"}, {"mu_M_error", "-"},
      {"S_c_error", "-"}, {"dx_second", "length"}, {"mu_M_second", "-"}};
  auto it = u.find(key);
  return it == u.end() ? "" : it->second;
}

void RunFile::addSample(const Sample& s, double dt) {
  t_.push_back(s.t);
  U_.push_back(s.U);
  FT_FN_.push_back(s.FT_FN);
  S_.push_back(s.S_tilde);
  vmax_.push_back(s.v_max);
  dt_.push_back(dt);
}

void RunFile::save(StateArchive& a) const {
  a.put("run.t", t_);
  a.put("run.U", U_);
  a.put("run.FT_FN", FT_FN_);
  a.put("run.S_tilde", S_);
  a.put("run.v_max", vmax_);
  a.put("run.dt", dt_);
  a.put("run.snapshots", (long long)snapshots_.size());
  for (std::size_t k = 0; k < snapshots_.size(); ++k) {
    const std::string p = "run.snapshot." + std::to_string(k) + ".";
    a.put(p + "t", snapshots_[k].t);
    a.put(p + "U", snapshots_[k].U);
    std::string names;
    for (const auto& [name, m] : snapshots_[k].point_data) {
      names += (names.empty() ? "" : ",") + name;
      a.putMatrix(p + name, m);
    }
    a.put(p + "fields", names);
  }
}

void RunFile::load(const StateArchive& a) {
  t_ = a.array("run.t");
  U_ = a.array("run.U");
  FT_FN_ = a.array("run.FT_FN");
  S_ = a.array("run.S_tilde");
  vmax_ = a.array("run.v_max");
  dt_ = a.array("run.dt");
  snapshots_.clear();
  for (long long k = 0; k < a.integer("run.snapshots"); ++k) {
    const std::string p = "run.snapshot." + std::to_string(k) + ".";
    FieldSnapshot s;
    s.t = a.real(p + "t");
    s.U = a.real(p + "U");
    std::stringstream names(a.text(p + "fields"));
    for (std::string name; std::getline(names, name, ',');) a.getMatrix(p + name, s.point_data[name]);
    snapshots_.push_back(std::move(s));
  }
}

void RunFile::setMesh(RowMatrix nodes, IndexMatrix cells, std::string xdmf_topology) {
  nodes_ = std::move(nodes);
  cells_ = std::move(cells);
  topology_ = std::move(xdmf_topology);
}

void RunFile::write(const std::string& path) const {
  quietHdf5();
  const bool mirror = std::isfinite(mirror_plane_) && nodes_.rows() > 0;
  const WrittenMesh w = mirror ? mirrored(nodes_, cells_, snapshots_, mirror_plane_)
                               : WrittenMesh{nodes_, cells_, snapshots_};
  UnitMap summary_units;
  for (const auto& [k, v] : summary) summary_units[k] = summaryUnit(k);
  writeAtomically(path, "out", [&](hid_t file) {
    writeAttributes(file, "/parameters", parameters, &parameter_units);
    {
      Id ts = makeGroup(file, "/timeseries");
      const std::pair<const char*, const std::vector<double>*> series[] = {
          {"t", &t_}, {"U", &U_}, {"FT_FN", &FT_FN_}, {"S_tilde", &S_}, {"v_max", &vmax_}, {"dt", &dt_}};
      for (const auto& [name, v] : series) writeVector(ts, name, *v, datasetUnit(name));
    }
    {
      Id ev = makeGroup(file, "/events");
      auto column = [&](const char* name, auto get) {
        std::vector<double> c;
        for (const auto& e : events) c.push_back(get(e));
        writeVector(ev, name, c, datasetUnit(name));
      };
      column("t_onset", [](const BulkSlip& e) { return e.t_onset; });
      column("U", [](const BulkSlip& e) { return e.U; });
      column("mu_peak", [](const BulkSlip& e) { return e.mu_peak; });
      column("U_peak", [](const BulkSlip& e) { return e.U_peak; });
      column("S_c", [](const BulkSlip& e) { return e.S_c; });
      column("S_onset", [](const BulkSlip& e) { return e.S_onset; });
      column("S_brp_max", [](const BulkSlip& e) { return e.S_brp_max; });
      std::vector<long long> brps;
      for (const auto& e : events) brps.push_back(e.brp_count);
      writeColumn(ev, "brp_count", brps, datasetUnit("brp_count"));
    }
    writeAttributes(file, "/summary", summary, &summary_units);
    if (w.nodes.rows() == 0) return;
    Id mesh = makeGroup(file, "/mesh");
    writeAttribute(mesh, "mirrored", (long long)mirror);
    writeArray(mesh, "nodes", w.nodes.data(), w.nodes.rows(), 3, H5T_NATIVE_DOUBLE, "length");
    writeArray(mesh, "cells", w.cells.data(), w.cells.rows(), w.cells.cols(), H5T_NATIVE_LLONG);
    Id fields = makeGroup(file, "/fields");
    for (std::size_t k = 0; k < w.snapshots.size(); ++k) {
      const auto& snap = w.snapshots[k];
      Id g = makeGroup(fields, std::to_string(k));
      writeAttribute(g, "t", snap.t);
      writeAttribute(g, "U", snap.U);
      for (const auto& [name, m] : snap.point_data)
        writeArray(g, name, m.data(), m.rows(), m.cols(), H5T_NATIVE_DOUBLE, datasetUnit(name));
    }
  });
  if (w.nodes.rows() > 0) {
    const std::filesystem::path xdmf = std::filesystem::path(path).replace_extension(".xdmf");
    writeXdmf(std::filesystem::path(path).filename().string(), xdmf.string(), w, topology_);
  }
}

void writeTableFile(const std::string& path, const AttributeMap& parameters, const std::string& group,
                    const Table& table) {
  quietHdf5();
  const std::size_t rows = table.columns.empty() ? 0 : columnSize(table.columns.begin()->second);
  for (const auto& [name, c] : table.columns)
    if (columnSize(c) != rows)
      throw std::logic_error("table column " + name + " has " + std::to_string(columnSize(c)) +
                             " rows, not " + std::to_string(rows));
  writeAtomically(path, "out", [&](hid_t file) {
    writeAttributes(file, "/parameters", parameters);
    Id g = makeGroup(file, "/" + group);
    for (const auto& [name, c] : table.columns) {
      auto u = table.units.find(name);
      writeColumn(g, name, c, u == table.units.end() ? "" : u->second);
    }
  });
}

std::vector<double> readDataset(const std::string& path, const std::string& dataset) {
  quietHdf5();
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  Id dset(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + dataset);
  Id space(H5Dget_space(dset), H5Sclose, "get space");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> v(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error("HDF5: cannot read " + dataset);
  return v;
}

Attribute readAttribute(const std::string& path, const std::string& object,
                        const std::string& name) {
  quietHdf5();
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  Id attr(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose, "open attribute " + object + "@" + name);
  return readAttr(attr);
}

void checkRunFile(const std::string& path, const std::string& parameter) {
  quietHdf5();
  if (!std::filesystem::is_regular_file(path))
    throw ParameterError(parameter, "parameter '" + parameter + "': no such file '" + path + "'");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw ParameterError(parameter, "parameter '" + parameter + "': '" + path +
                                        "' is not an HDF5 file (or it is truncated)");
  try {
    const Attribute v = readAttribute(path, "/parameters", "code");
    if (!std::holds_alternative<std::string>(v) || std::get<std::string>(v) != "groove")
      throw std::runtime_error("not ours");
  } catch (const std::exception&) {
    throw ParameterError(parameter, "parameter '" + parameter + "': '" + path +
                                        "' is not a groove run file");
  }
}

long long runFileSchema(const std::string& path, const std::string& parameter) {
  quietHdf5();
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  if (H5Aexists(file, "schema_version") <= 0) return 1;
  Id attr(H5Aopen(file, "schema_version", H5P_DEFAULT), H5Aclose, "open /@schema_version");
  const Attribute v = readAttr(attr);
  if (!std::holds_alternative<long long>(v))
    throw ParameterError(parameter, "parameter '" + parameter + "': '" + path +
                                        "': /@schema_version is not an integer");
  return std::get<long long>(v);
}

// ---- StateArchive (checkpoints) ----

namespace {
herr_t collectAttr(hid_t loc, const char* name, const H5A_info_t*, void* out) {
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return -1;
  Id attr(a, H5Aclose, "open attribute");
  (*static_cast<AttributeMap*>(out))[name] = readAttr(attr);
  return 0;
}

AttributeMap readAttributes(hid_t file, const char* group) {
  Id g(H5Gopen2(file, group, H5P_DEFAULT), H5Gclose, std::string("open group ") + group);
  AttributeMap m;
  hsize_t idx = 0;
  if (H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_INC, &idx, collectAttr, &m) < 0)
    throw std::runtime_error(std::string("HDF5: cannot read the attributes of ") + group);
  return m;
}

herr_t collectName(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}
}  // namespace

void writeCheckpoint(const StateArchive& a, const std::string& path) {
  quietHdf5();
  writeAtomically(path, "checkpoint", [&](hid_t file) {
    writeAttributes(file, "/parameters", a.parameters);
    Id state = makeGroup(file, "/state");
    for (const auto& [k, v] : a.scalars()) writeAttribute(state, k, v);
    for (const auto& [k, x] : a.arrays()) writeVector(state, k, x);
  });
}

StateArchive readCheckpoint(const std::string& path, const std::string& parameter) {
  quietHdf5();
  auto bad = [&](const std::string& why) {
    return ParameterError(parameter, "parameter '" + parameter + "': '" + path + "' " + why);
  };
  if (!std::filesystem::is_regular_file(path)) throw bad("does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw bad("is not an HDF5 file (or it is truncated)");
  StateArchive a;
  try {
    Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
    a.parameters = readAttributes(file, "/parameters");
    for (const auto& [k, v] : readAttributes(file, "/state")) a.put(k, v);
    Id state(H5Gopen2(file, "/state", H5P_DEFAULT), H5Gclose, "open /state");
    std::vector<std::string> names;
    hsize_t idx = 0;
    H5Literate(state, H5_INDEX_NAME, H5_ITER_INC, &idx, collectName, &names);
    for (const auto& n : names) {
      Id dset(H5Dopen2(state, n.c_str(), H5P_DEFAULT), H5Dclose, "open " + n);
      Id space(H5Dget_space(dset), H5Sclose, "get space");
      std::vector<double> v(std::size_t(H5Sget_simple_extent_npoints(space)));
      if (!v.empty() && H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
        throw std::runtime_error("cannot read " + n);
      a.put(n, v);
    }
  } catch (const std::runtime_error& e) {
    throw bad(std::string("is not a readable groove checkpoint (") + e.what() + ")");
  }
  auto code = a.parameters.find("code");
  if (code == a.parameters.end() || code->second != Attribute(std::string("groove")) || !a.has("kind"))
    throw bad("is not a groove checkpoint");
  return a;
}

}  // namespace groove
