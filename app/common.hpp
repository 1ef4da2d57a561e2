#pragma once
// Parameter groups shared by the subcommands, and the output conventions:
// --json prints one object on stdout; errors go to stderr with exit status 2.
#include <nlohmann/json.hpp>
#include <string>

#include "groove/core/design.hpp"
#include "groove/core/physics.hpp"
#include "groove/geometry/generator.hpp"
#include "groove/runfile/run_file.hpp"
#include "params.hpp"

namespace groove::app {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailure = 1;

/// The design as the user gives it: phi or the groove width l_g, not both.
struct DesignInput {
  GrooveDesign design;
  double groove_width = -1;  ///< < 0: not given
  /// Resolves phi from l_g when given and validates; throws ParameterError.
  GrooveDesign resolve(const ParamRegistry& reg) const;
};

void addMaterial(ParamRegistry& reg, Material& m);
void addFriction(ParamRegistry& reg, Friction& f);
void addLoading(ParamRegistry& reg, Loading& l);
void addDesign(ParamRegistry& reg, DesignInput& d);
/// The groups every physics subcommand takes, in --help order: loading, design,
/// material, friction.
void addBlockParameters(ParamRegistry& reg, Loading& l, DesignInput& d, Material& m, Friction& f);

/// Throws ParameterError(name) unless `path` can be created (its directory
/// exists and is writable). Creates nothing.
void requireWritable(const std::string& name, const std::string& path);

/// Throws ParameterError(name) unless `path` is a writable directory or one that
/// can be created with its parents. Creates nothing.
void requireCreatableDir(const std::string& name, const std::string& path);

/// The run file's (and --json's) name of a flag: underscores for hyphens (mu-s -> mu_s).
std::string fileKey(std::string flag);
/// Attributes for /parameters: the registry's values under their file keys, plus
/// code name and version.
AttributeMap parameterAttributes(const ParamRegistry& reg);
/// /parameters/units: the unit of every real-valued parameter, by file key.
UnitMap parameterUnits(const ParamRegistry& reg);
nlohmann::json toJson(const AttributeMap& m);

const char* version();

/// The shortest text that reads back as the same double (CLI arguments, CSV).
std::string shortest(double x);

/// The default mesh (chosen from the flat-block meshes of docs/accuracy.md: the
/// cheapest periodic mesh within 0.2% of graded H/16): dx = H/12,
/// or finer where a pillar would be less than two cells wide, graded by 1.2 up to
/// H/4 (x cells dx; z cells dx at the contact face and the plate edge; y cells dx
/// at the pushed end y = 0). Sets dx, and grading and dx_max unless given.
void applyDefaultMesh(const GrooveDesign& g, MeshOptions& m, bool grading_given, bool dx_max_given);

}  // namespace groove::app
