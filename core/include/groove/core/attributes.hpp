#pragma once
// Named values as the run file and checkpoints store them: a real, an integer or a
// string per name, and the unit of each.
#include <map>
#include <string>
#include <variant>

namespace groove {

using Attribute = std::variant<double, long long, std::string>;
using AttributeMap = std::map<std::string, Attribute>;
/// Unit of each entry of an attribute group ("length", "time", "-" for dimensionless).
using UnitMap = std::map<std::string, std::string>;

}  // namespace groove
