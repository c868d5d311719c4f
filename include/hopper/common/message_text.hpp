#pragma once
// Pieces of error messages that come from untrusted input: a user's text is quoted clipped to
// a readable length with unprintable bytes escaped, numbers are printed with at most six
// significant digits, and a message is kept on one line (the CLI prints exactly one line per
// failure, docs/robustness.md).
#include <cstddef>
#include <string>
#include <string_view>

namespace hopper {

/// `text` in single quotes, shown in about `max_chars` printable characters: control,
/// quote and non-ASCII bytes become \xNN (4 characters each), a longer text is cut and
/// marked "... (N bytes)".
std::string quote_input(std::string_view text, std::size_t max_chars = 80);

/// `value` with at most 6 significant digits ("%.6g"): 1e+308, 0.1, -3.5, nan, inf.
std::string short_number(double value);

/// `message` on one line: line breaks and other control bytes become spaces, runs of spaces
/// collapse, and the whole is clipped to `max_chars` (an exception's what() may hold anything).
std::string one_line(std::string_view message, std::size_t max_chars = 400);

}  // namespace hopper
