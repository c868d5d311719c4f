#pragma once
// Two kinds of runtime failure, mapped by the CLI to exit codes (docs/robustness.md
// contract"): bad input from the user (exit 2) and a computation that could not deliver
// (exit 1). Both carry a message that says what and where.
#include <stdexcept>
#include <string>
#include <utility>

namespace hopper {

/// Bad input: unknown names, invalid parameter values, malformed files.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  /// Bad input in one field of a request ("from/to", "range", "y0"): what() is the message
  /// alone, and each front end names the field its own way (--from/--to; from_/to), so the
  /// library's rules need not know the spelling of either.
  InputError(std::string field, const std::string& what)
      : std::runtime_error(what), field_(std::move(field)) {}
  /// The request field(s) concerned, '/'-separated snake_case names; empty if not known.
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// Runs `f` (a parser or check of one request field), naming `field` in an InputError it
/// throws; returns what `f` returns.
template <class F>
auto with_field(const char* field, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(field, e.what());
  }
}

/// A well-posed computation that did not deliver (no periodic orbit, cannot hop, ...).
class ComputationError : public std::runtime_error {
 public:
  explicit ComputationError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace hopper
