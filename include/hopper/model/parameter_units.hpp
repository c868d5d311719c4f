#pragma once
// The units of the Table 1 parameters, for axis labels and tables ("[N]" for Fmax).
#include <string>

namespace hopper {

/// The unit of a Table 1 parameter in brackets ("[kg]" for m, "[1]" for a dimensionless one);
/// an empty string for a name that is not a Table 1 parameter.
inline std::string parameter_unit(const std::string& name) {
  struct Entry {
    const char* name;
    const char* unit;
  };
  static const Entry kUnits[] = {{"l0", "[m]"},     {"m", "[kg]"},   {"g", "[m/s^2]"},
                                 {"Fmax", "[N]"},   {"lopt", "[m]"}, {"w", "[1]"},
                                 {"vmax", "[m/s]"}, {"K", "[1]"},    {"N", "[1]"},
                                 {"k", "[1/m]"},    {"mu", "[s/m]"}};
  for (const Entry& e : kUnits)
    if (name == e.name) return e.unit;
  return "";
}

}  // namespace hopper
