#include "hopper/common/quantities.hpp"

#include <cctype>

namespace hopper {

namespace {

struct NamedUnit {
  const char* name;
  const char* unit;
};

// One entry per name. "1": a dimensionless number; "-": text, a flag (0/1) or a count.
constexpr NamedUnit kQuantities[] = {
    // State, time and the hop.
    {"t", "s"},
    {"y", "m"},
    {"ydot", "m/s"},
    {"ta", "s"},
    {"a", "1"},
    {"force", "N"},
    {"contraction", "m"},  // l0 - y
    {"phase", "-"},
    {"stance", "-"},
    {"hop", "-"},
    {"status", "-"},
    {"hop_status", "-"},  // how one hop ended (simulate --apex-only); status: the run
    {"fate", "-"},
    {"converged", "-"},
    {"hops", "-"},
    {"next_apex", "m"},
    {"next_apex_lo", "m"},  // a proven band around next_apex (returnmap --enclose)
    {"next_apex_hi", "m"},
    {"enclosure", "-"},
    // Periodic orbits and their measures (orbit_measures.hpp, scorecard.hpp).
    {"y_star", "m"},  // a fixed point of the apex map
    {"y_max", "m"},   // the apex of the periodic orbit
    {"frequency", "Hz"},
    {"period", "s"},
    {"floquet", "1"},
    {"abs_floquet", "1"},
    {"stable", "-"},
    {"C_EL", "1"},
    {"W_CE", "J"},
    {"P_H", "1"},
    {"P_W", "1"},
    {"TV_a", "1"},
    {"a_max", "1"},
    {"kappa", "1"},
    {"y0", "m"},
    {"LIM1", "1"},
    {"LIM2", "1"},
    {"LIM3", "1"},
    {"LIM1_verified", "1"},
    {"LIM2_verified", "1"},
    {"LIM3_verified", "1"},
    {"r_proof", "1"},    // a proven lower bound of LIM1 (lim --method proof)
    {"lower_gap", "m"},  // the starts above l0 the proof leaves unproven
    {"feasible", "-"},
    {"seeded", "-"},
    // LIM history (lim.hpp): the iteration's radius and the start it tried.
    {"iteration", "-"},
    {"R", "1"},
    {"samples", "-"},
    {"start_y", "m"},
    {"start_ta", "s"},
    {"start_ydot", "m/s"},
    // Sweeps and continuation.
    {"point", "-"},
    {"fixed_point", "-"},
    {"branch", "-"},
    {"type", "-"},
    // The comparison table (table2.hpp) in long form.
    {"rank", "-"},
    {"system", "-"},
    {"controller", "-"},
    {"measure", "-"},
    {"value", "1"},  // in the unit of its measure
    {"paper", "1"},
    {"difference", "1"},
    {"limited_by_box", "-"},
    // Figures.
    {"index", "-"},
    {"asymmetric", "-"},
    {"inside", "-"},
    {"marker", "-"},
    // GA history.
    {"generation", "-"},
    {"best_fitness", "1"},
    {"mean_fitness", "1"},
    {"evaluations", "-"},
    {"elapsed_s", "s"},  // the history's key in JSON and Python too
    // Table 1 parameters.
    {"l0", "m"},
    {"m", "kg"},
    {"g", "m/s^2"},
    {"Fmax", "N"},
    {"lopt", "m"},
    {"w", "1"},
    {"vmax", "m/s"},
    {"K", "1"},
    {"N", "1"},
    {"k", "1/m"},
    {"mu", "s/m"},
    // Feedback controllers (feedback_controller.hpp): parameters a continuation varies, the
    // apex activation of an orbit on the (y, a) section and the multipliers' parts.
    {"u0", "1"},
    {"G_F", "1"},
    {"G_L", "1"},
    {"G_V", "1"},
    {"l_ref", "m"},
    {"delay", "s"},
    {"u_flight", "1"},
    {"tau_act", "s"},
    {"tau_deact", "s"},
    {"a_star", "1"},
    {"next_a", "1"},  // the next apex's activation (returnmap of a feedback controller)
    {"mu1_re", "1"},
    {"mu1_im", "1"},
    {"mu2_re", "1"},
    {"mu2_im", "1"},
};

/// "node_3": the value of a nodal profile's node k.
bool is_profile_node(const std::string& name) {
  const std::string prefix = "node_";
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  for (std::size_t i = prefix.size(); i < name.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

}  // namespace

std::optional<std::string> quantity_unit(const std::string& name) {
  for (const NamedUnit& q : kQuantities)
    if (name == q.name) return std::string(q.unit);
  if (is_profile_node(name)) return std::string("1");
  return std::nullopt;
}

std::vector<std::string> quantity_names() {
  std::vector<std::string> out;
  for (const NamedUnit& q : kQuantities) out.emplace_back(q.name);
  return out;
}

}  // namespace hopper
