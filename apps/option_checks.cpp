#include "option_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "hopper/common/message_text.hpp"

namespace hopper::cli {

CLI::Validator integer_in(long long lo, long long hi, long long multiple_of) {
  std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (multiple_of > 1) range += " multiple of " + std::to_string(multiple_of);
  return CLI::Validator(
      [lo, hi, multiple_of, range](std::string& text) -> std::string {
        const std::string expected =
            "must be an integer in " + range + " (got " + quote_input(text) + ")";
        if (text.empty()) return expected;
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (errno != 0 || end != text.c_str() + text.size() || v < lo || v > hi ||
            (multiple_of > 1 && v % multiple_of != 0))
          return expected;
        return {};
      },
      range);
}

CLI::Validator number_in(double lo, double hi, bool open_low) {
  const std::string range =
      (open_low ? "(" : "[") + short_number(lo) + ", " + short_number(hi) + "]";
  return CLI::Validator(
      [lo, hi, open_low, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
        const bool low_ok = open_low ? v > lo : v >= lo;
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || !low_ok ||
            !(v <= hi))
          return "must be a finite number in " + range + " (got " + quote_input(text) + ")";
        return {};
      },
      range);
}

CLI::Validator seed_range() { return integer_in(0, static_cast<long long>(kMaxSeed)); }

}  // namespace hopper::cli
