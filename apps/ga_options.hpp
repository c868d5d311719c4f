#pragma once
// The options shared by `hopper ga` and `hopper baselines`: the GA budget, the profile family
// and the LIM screening inside the search.
#include <CLI/CLI.hpp>
#include <string>

#include "hopper/optim/genetic_search.hpp"

namespace hopper::cli {

/// --family --nodes --window --interpolation --extension --pulses --tau-act --tau-deact, kept as
/// text until apply() parses them (so parse errors name the option).
struct FamilyArgs {
  std::string family = "nodal", interpolation = "pchip", extension = "hold";
  int nodes = 12, pulses = 0;
  double window = 0.5, tau_act = 0.015, tau_deact = 0.05;
  void add_to(CLI::App& sub);
  /// Throws InputError naming the option.
  FamilyOptions apply() const;
};

/// --seed --population --generations --islands --threads --nlopt-evals, bound to `o`.
void add_ga_budget_options(CLI::App& sub, GeneticSearchOptions& o);

/// --screen-iterations "A,B,C" (LIM1, LIM2, LIM3 trajectories inside the search) into `text`.
void add_screening_option(CLI::App& sub, std::string& text);
/// Parses --screen-iterations (empty: keep the defaults); throws InputError.
void apply_screening(const std::string& text, ScreeningOptions& s);

}  // namespace hopper::cli
