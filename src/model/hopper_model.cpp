#include "hopper/model/hopper_model.hpp"

namespace hopper {

HopperModel::HopperModel(const Parameters& params, ForceLength fl, ForceVelocity fv)
    : params_(params) {
  params_.validate();
  fl_ = ForceLengthRelation(fl, params_);
  fv_ = ForceVelocityRelation(fv, params_);
}

std::string HopperModel::name() const { return to_string(fl_.kind) + "-" + to_string(fv_.kind); }

}  // namespace hopper
