#include "option_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "hopper/common/errors.hpp"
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

CLI::Validator range_shown(long long lo, long long hi) {
  return CLI::Validator([](std::string&) { return std::string(); },
                        "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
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

CLI::Validator range_values_in(double lo, double hi, bool open_low) {
  const CLI::Validator each = number_in(lo, hi, open_low);
  return CLI::Validator(
      [each](std::string& text) -> std::string {
        const auto colon = text.find(':');
        if (colon == std::string::npos) return each(text);
        for (std::string part : {text.substr(0, colon), text.substr(colon + 1)}) {
          const std::string e = each(part);
          if (!e.empty()) return e;
        }
        return {};
      },
      each.get_description());
}

CLI::Validator seed_range() { return integer_in(0, static_cast<long long>(kMaxSeed)); }

std::optional<std::pair<double, double>> range_option(const std::vector<std::string>& tokens,
                                                      const std::string& flag) {
  if (tokens.empty()) return std::nullopt;
  std::string lo_text, hi_text;
  if (tokens.size() == 1 && tokens[0].find(':') != std::string::npos) {
    lo_text = tokens[0].substr(0, tokens[0].find(':'));
    hi_text = tokens[0].substr(tokens[0].find(':') + 1);
  } else if (tokens.size() == 2) {
    lo_text = tokens[0];
    hi_text = tokens[1];
  }
  auto number = [](const std::string& t, double& v) {
    char* end = nullptr;
    v = std::strtod(t.c_str(), &end);
    return !t.empty() && end == t.c_str() + t.size() && std::isfinite(v) && std::abs(v) <= 1000;
  };
  double lo = 0, hi = 0;
  if (!number(lo_text, lo) || !number(hi_text, hi) || !(hi > lo)) {
    std::string given;
    for (const auto& t : tokens) given += (given.empty() ? "" : " ") + t;
    throw InputError(flag + ": malformed range " + quote_input(given) +
                     " (expected lo:hi or lo hi with lo < hi, finite, within [-1000, 1000])");
  }
  return std::pair{lo, hi};
}

}  // namespace hopper::cli
