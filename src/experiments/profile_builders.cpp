#include "hopper/experiments/profile_builders.hpp"

#include <algorithm>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

std::shared_ptr<const Activation> tabulated_activation(std::vector<double> t, std::vector<double> a,
                                                       const std::string& interpolation,
                                                       const std::string& extension) {
  if (t.size() > kMaxTablePoints || a.size() > kMaxTablePoints)
    throw InputError("tabulated profile: at most " + short_number(kMaxTablePoints) +
                     " points (got " + std::to_string(std::max(t.size(), a.size())) + ")");
  return std::make_shared<TabulatedProfile>(
      std::move(t), std::move(a), parse_interpolation(interpolation), parse_extension(extension));
}

std::shared_ptr<const Activation> nodal_activation(std::vector<double> nodes, double window,
                                                   const std::string& interpolation,
                                                   const std::string& extension) {
  if (nodes.size() < 2 || nodes.size() > kMaxNodes)
    throw InputError("nodal profile: 2 to " + std::to_string(kMaxNodes) + " nodes (got " +
                     std::to_string(nodes.size()) + ")");
  if (!(window >= kMinWindow && window <= kMaxWindow))
    throw InputError("nodal profile: window must be a finite number in [" +
                     short_number(kMinWindow) + ", " + short_number(kMaxWindow) + "] s (got " +
                     short_number(window) + ")");
  return std::make_shared<NodalProfile>(
      std::move(nodes), window, parse_interpolation(interpolation), parse_extension(extension));
}

std::shared_ptr<const Activation> constant_activation(double a) {
  return std::make_shared<ConstantActivation>(a);
}

bool profile_file_records_system(const std::string& path) { return !is_csv_path(path); }

}  // namespace hopper
