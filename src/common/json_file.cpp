#include "hopper/common/json_file.hpp"

#include <filesystem>
#include <fstream>

#include "hopper/common/errors.hpp"

namespace hopper {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw InputError(what + " '" + path + "' is not a regular file");
  }
  std::ifstream in(path);
  if (!in) throw InputError("cannot open " + what + " '" + path + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what + " '" + path + "' is not valid JSON: " + e.what());
  }
}

}  // namespace hopper
