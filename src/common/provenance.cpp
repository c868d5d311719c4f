#include "hopper/common/provenance.hpp"

#include <chrono>
#include <ctime>

#include "hopper/version.hpp"

namespace hopper {

nlohmann::json provenance(const nlohmann::json& extra) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  nlohmann::json p = {
      {"tool", "hopper"}, {"version", kVersion}, {"commit", kGitCommit}, {"written_utc", buf}};
  if (extra.is_object()) p.update(extra);
  return p;
}

}  // namespace hopper
