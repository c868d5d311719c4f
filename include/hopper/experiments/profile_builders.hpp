#pragma once
// Profiles a front end builds from numbers (Python's hopper.tabulated, hopper.nodal and
// hopper.constant), held to the limits the profile files are read with (profile_io.hpp), so
// that a profile built in memory is one a file could hold.
#include <memory>
#include <string>
#include <vector>

#include "hopper/model/activation.hpp"

namespace hopper {

/// a(t) from a table: times t [s] strictly increasing, values a in [0, 1], 2 to
/// kMaxTablePoints points; interpolation "linear" | "pchip" | "pchip-matlab", extension
/// "hold" | "periodic". Throws InputError naming the point or the name.
std::shared_ptr<const Activation> tabulated_activation(std::vector<double> t, std::vector<double> a,
                                                       const std::string& interpolation,
                                                       const std::string& extension);

/// The GA's nodal profile: 2 to kMaxNodes node values in [0, 1] equally spaced over
/// [0, window] s, window in [kMinWindow, kMaxWindow]. Throws InputError.
std::shared_ptr<const Activation> nodal_activation(std::vector<double> nodes, double window,
                                                   const std::string& interpolation,
                                                   const std::string& extension);

/// a(t_a) = a, a in [0, 1]. Throws InputError.
std::shared_ptr<const Activation> constant_activation(double a);

/// Whether a profile file records the system it was made for: a hopper-profile JSON does, a
/// CSV table t_s,a (a(t) only) does not, and runs on the system a front end names.
bool profile_file_records_system(const std::string& path);

}  // namespace hopper
