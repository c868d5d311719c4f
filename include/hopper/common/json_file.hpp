#pragma once
// Reading JSON input files (configs, profiles, baselines) with errors that name the file.
#include <nlohmann/json.hpp>
#include <string>

namespace hopper {

/// Parses the JSON document in `path`. `what` names the file's role in messages ("profile
/// file", "config file"). Throws InputError: missing, not a regular file, not valid JSON.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

}  // namespace hopper
