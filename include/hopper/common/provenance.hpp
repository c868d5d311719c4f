#pragma once
// The provenance block every file the tool writes carries: which tool, version and commit
// wrote it, and when (UTC).
#include <nlohmann/json.hpp>

namespace hopper {

/// {"tool": "hopper", "version", "commit", "written_utc"} with the fields of `extra` added
/// (or replaced) when it is an object.
nlohmann::json provenance(const nlohmann::json& extra = nlohmann::json::object());

}  // namespace hopper
