#pragma once
// Two kinds of runtime failure, mapped by the CLI to exit codes (docs/robustness.md
// contract"): bad input from the user (exit 2) and a computation that could not deliver
// (exit 1). Both carry a message that says what and where.
#include <stdexcept>
#include <string>

namespace hopper {

/// Bad input: unknown names, invalid parameter values, malformed files.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// A well-posed computation that did not deliver (no periodic orbit, cannot hop, ...).
class ComputationError : public std::runtime_error {
 public:
  explicit ComputationError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace hopper
