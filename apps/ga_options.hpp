#pragma once
// The options of `hopper baselines` it shares with `hopper ga` (whose are SearchRequest's
// table): the profile family and the LIM screening inside the search, kept as typed until
// the library (experiments/search_request.hpp) decides what they mean.
#include <CLI/CLI.hpp>
#include <string>

#include "hopper/experiments/search_request.hpp"

namespace hopper::cli {

/// --family --nodes --window --interpolation --extension --pulses --tau-act --tau-deact, kept as
/// typed until FamilyRequest::options(option_names) parses them.
void add_family_options(CLI::App& sub, FamilyRequest& f);

/// --screen-iterations "A,B,C" (LIM1, LIM2, LIM3 trajectories inside the search) into `text`
/// (parse_screening reads it).
void add_screening_option(CLI::App& sub, std::string& text);

}  // namespace hopper::cli
