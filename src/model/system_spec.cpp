#include "hopper/model/system_spec.hpp"

#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

nlohmann::json to_json(const SystemSpec& s) {
  return {{"fl", to_string(s.fl)}, {"fv", to_string(s.fv)}, {"parameters", s.parameters.to_json()}};
}

SystemSpec system_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("system must be an object (got " + describe_json(j) + ")");
  SystemSpec s;
  s.fl = parse_force_length(json_string_or(j, "system", "fl", ""));
  s.fv = parse_force_velocity(json_string_or(j, "system", "fv", ""));
  if (const nlohmann::json* p = json_object_or_null(j, "system", "parameters")) {
    try {
      s.parameters.apply_json(*p);
      s.parameters.validate();
    } catch (const InputError& e) {
      throw InputError(std::string("system.parameters: ") + e.what());
    }
  }
  return s;
}

}  // namespace hopper
