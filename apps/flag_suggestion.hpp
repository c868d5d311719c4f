#pragma once
// "Did you mean": for a command line CLI11 refused, the closest known option to each
// unknown --flag, so a typo gets its correction instead of only a pointer to --help.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace hopper::cli {

/// For the first argument of `args` that looks like a long option (--name or --name=value)
/// and is none of the options of `app` or of its parsed subcommand: " (did you mean --x?)"
/// with the closest such option (at most 2 edits away, and fewer than half the name's
/// letters); else an empty string.
std::string flag_suggestion(const CLI::App& app, const std::vector<std::string>& args);

}  // namespace hopper::cli
