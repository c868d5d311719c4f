#pragma once
// Range checks of numeric options, attached with CLI11's ->check(): they run before any
// work, their description documents the range in --help ("INT:[1, 100000]"), and a failure
// is one line naming the option ("--hops: must be an integer in [1, 100000] (got '0')").
// Non-finite numbers (nan, inf) never pass.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/common/seeds.hpp"

namespace hopper::cli {

/// An integer in [lo, hi]; `multiple_of` > 1 also requires divisibility.
CLI::Validator integer_in(long long lo, long long hi, long long multiple_of = 1);
/// Shows the range [lo, hi] in --help without checking it: for an option whose request
/// refuses a value with its own, fuller message (the same words from Python).
CLI::Validator range_shown(long long lo, long long hi);
/// A finite number in [lo, hi], or (lo, hi] with `open_low`.
CLI::Validator number_in(double lo, double hi, bool open_low = false);
/// Each value of a range option (range_option below): a number, or both of "lo:hi", in
/// [lo, hi] (or (lo, hi] with `open_low`).
CLI::Validator range_values_in(double lo, double hi, bool open_low = false);
/// Seeds: an integer in [0, 4294967295] (the same range for every command).
CLI::Validator seed_range();

/// A range option, the same spelling for every command: "lo:hi" or two values "lo hi"
/// (attach with ->expected(1, 2)); finite, lo < hi, |lo| and |hi| at most 1000. No tokens:
/// nullopt. Throws InputError naming `flag`.
std::optional<std::pair<double, double>> range_option(const std::vector<std::string>& tokens,
                                                      const std::string& flag);

}  // namespace hopper::cli
