#include "ga_options.hpp"

#include "cli_common.hpp"
#include "option_checks.hpp"

namespace hopper::cli {

void add_family_options(CLI::App& sub, FamilyRequest& f) {
  sub.add_option("--family", f.family, "profile family: nodal | stimulation | bump")
      ->capture_default_str();
  sub.add_option("--nodes", f.nodes, "nodes of a(t) (nodal) or of u(t) (stimulation)")
      ->capture_default_str()
      ->check(integer_in(2, static_cast<long long>(kMaxNodes)));
  sub.add_option("--window", f.window, "activation window T_w [s]")
      ->capture_default_str()
      ->check(number_in(kMinWindow, kMaxWindow));
  sub.add_option("--interpolation", f.interpolation,
                 "pchip (Boost end slopes) | pchip-matlab (MATLAB/SciPy end slopes) | linear")
      ->capture_default_str();
  sub.add_option("--extension", f.extension, "outside the window: hold | periodic")
      ->capture_default_str();
  sub.add_option("--pulses", f.pulses, "stimulation: k on/off pulses instead of a nodal u(t)")
      ->capture_default_str();
  sub.add_option("--tau-act", f.tau_act, "stimulation: activation time constant [s]")
      ->capture_default_str();
  sub.add_option("--tau-deact", f.tau_deact, "stimulation: deactivation time constant [s]")
      ->capture_default_str();
}

void add_screening_option(CLI::App& sub, std::string& text) {
  const auto& n = ScreeningOptions{}.iterations;
  sub.add_option("--screen-iterations", text,
                 "LIM trajectories inside the search for LIM1,LIM2,LIM3 (default " +
                     std::to_string(n[0]) + "," + std::to_string(n[1]) + "," +
                     std::to_string(n[2]) + "; reported profiles always get the Table 3 LIM)");
}

}  // namespace hopper::cli
