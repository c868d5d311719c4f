#pragma once
// A system as the files and front ends name it: the force-length and force-velocity relations
// and the Table 1 parameters. Profile files record one under "system" (profile_io.hpp).
#include <nlohmann/json.hpp>

#include "hopper/model/hopper_model.hpp"

namespace hopper {

struct SystemSpec {
  ForceLength fl = ForceLength::constant;
  ForceVelocity fv = ForceVelocity::linear;
  Parameters parameters;
  HopperModel model() const { return HopperModel(parameters, fl, fv); }
};

/// {"fl", "fv", "parameters"}.
nlohmann::json to_json(const SystemSpec& s);
/// The inverse of to_json; unknown relations and out-of-range parameters throw InputError
/// ("system.parameters: ...").
SystemSpec system_from_json(const nlohmann::json& j);

}  // namespace hopper
