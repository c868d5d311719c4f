#include "hopper/common/json_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {
namespace {

struct TooDeep {};

/// nlohmann's parse error without its "[json.exception...]" tag and with the echoed input
/// ("last read: '...'") clipped: it can hold a whole string of the user's file.
std::string parse_error_text(const std::string& what) {
  std::string s = what;
  if (s.rfind("[json.exception.", 0) == 0) {
    const auto close = s.find("] ");
    if (close != std::string::npos) s = s.substr(close + 2);
  }
  const std::string mark = "last read: '";
  const auto begin = s.find(mark);
  if (begin != std::string::npos) {
    const auto inner = begin + mark.size();
    auto end = s.find("'; expected", inner);
    if (end == std::string::npos) end = s.rfind('\'');
    if (end != std::string::npos && end >= inner)
      s = s.substr(0, begin) + "last read: " + quote_input(s.substr(inner, end - inner), 40) +
          s.substr(end + 1);
  }
  return one_line(s);
}

[[noreturn]] void bad_field(const std::string& where, const std::string& key,
                            const std::string& expected, const nlohmann::json* value) {
  throw InputError(json_field_path(where, key) + " must be " + expected + " (got " +
                   (value ? describe_json(*value) : std::string("nothing")) + ")");
}

std::string range_text(double lo, double hi) {
  return "[" + short_number(lo) + ", " + short_number(hi) + "]";
}

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
  const auto limit_depth = [](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    if ((event == nlohmann::json::parse_event_t::object_start ||
         event == nlohmann::json::parse_event_t::array_start) &&
        depth >= kJsonMaxDepth)
      throw TooDeep{};
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), limit_depth);
  } catch (const TooDeep&) {
    throw InputError(source + " is not valid JSON here: nested deeper than " +
                     std::to_string(kJsonMaxDepth) + " levels");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + " is not valid JSON: " + parse_error_text(e.what()));
  }
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  const std::string source = what + " " + quote_input(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError("cannot open " + source + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(source + " is not a regular file");
  if (static_cast<std::size_t>(st.st_size) > kJsonMaxBytes)
    throw InputError(source + " is larger than " + std::to_string(kJsonMaxBytes >> 20) + " MB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + source);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError("cannot read " + source);
  return parse_json_text(text, source);
}

std::string json_field_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string describe_json(const nlohmann::json& value) {
  if (value.is_number()) return short_number(value.get<double>());
  if (value.is_string())
    return "the string " + quote_input(value.get_ref<const std::string&>(), 40);
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  return std::string(value.is_null() ? "null" : value.is_array() ? "an array" : "an object");
}

double json_number(const nlohmann::json& object, const std::string& where, const std::string& key,
                   double lo, double hi) {
  const auto it = object.find(key);
  const nlohmann::json* v = it == object.end() ? nullptr : &*it;
  const std::string expected = "a number in " + range_text(lo, hi);
  if (!v || !v->is_number()) bad_field(where, key, expected, v);
  const double x = v->get<double>();
  if (!std::isfinite(x) || x < lo || x > hi) bad_field(where, key, expected, v);
  return x;
}

double json_number_or(const nlohmann::json& object, const std::string& where,
                      const std::string& key, double lo, double hi, double fallback) {
  if (!object.contains(key)) return fallback;
  return json_number(object, where, key, lo, hi);
}

long long json_integer_or(const nlohmann::json& object, const std::string& where,
                          const std::string& key, long long lo, long long hi, long long fallback) {
  const auto it = object.find(key);
  if (it == object.end()) return fallback;
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!it->is_number()) bad_field(where, key, expected, &*it);
  const double x = it->get<double>();
  if (!(x >= static_cast<double>(lo) && x <= static_cast<double>(hi)) || std::floor(x) != x)
    bad_field(where, key, expected, &*it);
  return it->is_number_integer() ? it->get<long long>() : static_cast<long long>(x);
}

std::string json_string_or(const nlohmann::json& object, const std::string& where,
                           const std::string& key, const std::string& fallback) {
  const auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_string()) bad_field(where, key, "a string", &*it);
  return it->get<std::string>();
}

std::vector<double> json_numbers(const nlohmann::json& object, const std::string& where,
                                 const std::string& key, double lo, double hi,
                                 std::size_t max_count) {
  const auto it = object.find(key);
  const std::string expected =
      "an array of at most " + std::to_string(max_count) + " numbers in " + range_text(lo, hi);
  if (it == object.end() || !it->is_array() || it->size() > max_count)
    bad_field(where, key, expected, it == object.end() ? nullptr : &*it);
  std::vector<double> out;
  out.reserve(it->size());
  for (std::size_t i = 0; i < it->size(); ++i) {
    const nlohmann::json& v = (*it)[i];
    const std::string element = key + "[" + std::to_string(i) + "]";
    if (!v.is_number()) bad_field(where, element, "a number in " + range_text(lo, hi), &v);
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      bad_field(where, element, "a number in " + range_text(lo, hi), &v);
    out.push_back(x);
  }
  return out;
}

const nlohmann::json* json_object_or_null(const nlohmann::json& object, const std::string& where,
                                          const std::string& key) {
  const auto it = object.find(key);
  if (it == object.end()) return nullptr;
  if (!it->is_object()) bad_field(where, key, "an object", &*it);
  return &*it;
}

namespace {

/// `text` without the lines that begin with `prefix`.
std::string without_lines(const std::string& text, const std::string& prefix) {
  if (prefix.empty()) return text;
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) != 0) out += line + "\n";
  return out;
}

}  // namespace

bool same_apart_from_provenance(const std::string& path, const std::string& text,
                                const std::string& provenance_prefix) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream old;
  old << in.rdbuf();
  if (!in.good() && !in.eof()) return false;
  const std::string before = old.str();
  if (before == text) return true;
  nlohmann::json a = nlohmann::json::parse(before, nullptr, false);
  nlohmann::json b = nlohmann::json::parse(text, nullptr, false);
  if (!a.is_discarded() && !b.is_discarded() && a.is_object() && b.is_object()) {
    a.erase("provenance");
    b.erase("provenance");
    return a == b;
  }
  return !provenance_prefix.empty() &&
         without_lines(before, provenance_prefix) == without_lines(text, provenance_prefix);
}

}  // namespace hopper
