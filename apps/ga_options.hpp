#pragma once
// The options shared by `hopper ga` and `hopper baselines`: the GA budget, the profile family
// and the LIM screening inside the search, bound to the fields of a SearchRequest
// (experiments/search_request.hpp), which decides what they mean.
#include <CLI/CLI.hpp>
#include <string>

#include "hopper/experiments/search_request.hpp"

namespace hopper::cli {

/// --family --nodes --window --interpolation --extension --pulses --tau-act --tau-deact, kept as
/// typed until FamilyRequest::options(option_names) parses them.
void add_family_options(CLI::App& sub, FamilyRequest& f);

/// --seed --population --generations --islands --threads --nlopt-evals, bound to the request's
/// budget.
void add_ga_budget_options(CLI::App& sub, SearchRequest& r);

/// --screen-iterations "A,B,C" (LIM1, LIM2, LIM3 trajectories inside the search) into `text`
/// (parse_screening reads it).
void add_screening_option(CLI::App& sub, std::string& text);

}  // namespace hopper::cli
