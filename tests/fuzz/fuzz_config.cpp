// libFuzzer target: a --params file's text through the depth-limited JSON reader and the
// parameter-override checks (read_parameter_config's path without the file). Any outcome
// but InputError -- a crash, a sanitizer report, another exception -- is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json j = hopper::parse_json_text(text, "config file 'fuzz'");
    const nlohmann::json& parameters = j.contains("parameters") ? j["parameters"] : j;
    hopper::Parameters p;
    for (const auto& [name, value] : hopper::Parameters::assignments(parameters))
      p.set(name, value);
    p.validate();
    (void)p.to_json().dump();
  } catch (const hopper::InputError&) {
  }
  return 0;
}
