#pragma once
// The units of the Table 1 parameters, for axis labels and tables ("[N]" for Fmax), from the
// one vocabulary of names and units (common/quantities.hpp).
#include <algorithm>
#include <string>

#include "hopper/common/quantities.hpp"
#include "hopper/model/parameters.hpp"

namespace hopper {

/// The unit of a Table 1 parameter in brackets ("[kg]" for m, "[1]" for a dimensionless one);
/// an empty string for a name that is not a Table 1 parameter.
inline std::string parameter_unit(const std::string& name) {
  const auto& names = Parameters::names();
  if (std::find(names.begin(), names.end(), name) == names.end()) return "";
  return "[" + quantity_unit(name).value_or("?") + "]";
}

}  // namespace hopper
