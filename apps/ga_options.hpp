#pragma once
// The GA budget options shared by `hopper ga` and `hopper baselines`.
#include <CLI/CLI.hpp>
#include <string>

#include "hopper/optim/genetic_search.hpp"

namespace hopper::cli {

/// --seed --population --generations --islands --threads --nodes --window --interpolation
/// --nlopt-evals, bound to `o` (and `interpolation`, parsed by the command).
void add_ga_budget_options(CLI::App& sub, GeneticSearchOptions& o, std::string& interpolation);

}  // namespace hopper::cli
