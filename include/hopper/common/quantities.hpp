#pragma once
// The tool's vocabulary: one name per quantity, the same in CSV headers, JSON keys, Python
// and the docs, each with its unit. A CSV header is a list of these names; the units travel
// in the file's "# units:" line (csv.hpp), not in the names ("y", not "y_m").
#include <optional>
#include <string>
#include <vector>

namespace hopper {

/// The unit of a named quantity: "m", "s", "N", "J", "Hz", "m/s", "1" for a dimensionless
/// number, "-" for text, a flag or a count; nullopt for a name the vocabulary does not have.
/// Table 1 parameters ("Fmax" -> "N") and profile nodes ("node_3" -> "1") included.
std::optional<std::string> quantity_unit(const std::string& name);

/// Every name of the vocabulary (for docs and tests), Table 1 parameters included.
std::vector<std::string> quantity_names();

}  // namespace hopper
