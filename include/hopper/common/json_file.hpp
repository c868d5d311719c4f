#pragma once
// Reading JSON input (configs, profiles, baselines) defensively: bounded file size and
// nesting depth (so nothing downstream recurses without bound), and typed field access whose
// errors name the field by its path in the document ("activation.kappa") with the value
// found. Every failure is an InputError.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hopper {

constexpr int kJsonMaxDepth = 64;                  ///< nested objects/arrays
constexpr std::size_t kJsonMaxBytes = 256u << 20;  ///< input files larger than this are refused

/// Parses `text`; `source` names it in messages ("profile file 'x.json'"). Throws
/// InputError "<source> is not valid JSON: ..." (also for nesting deeper than kJsonMaxDepth).
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

/// Reads and parses a regular file of at most kJsonMaxBytes; `what` names its role in
/// messages ("profile file", "config file").
nlohmann::json read_json_file(const std::string& path, const std::string& what);

/// "parent.key" (or "key" at the top level): how messages name a field.
std::string json_field_path(const std::string& parent, const std::string& key);

/// What a value is, for messages: the number (6 digits), a clipped quoted string, or the type.
std::string describe_json(const nlohmann::json& value);

/// The number `object[key]` (object at `where`), finite and in [lo, hi]. Throws InputError
/// "<where>.<key> must be a number in [lo, hi] (got ...)" when missing or wrong.
double json_number(const nlohmann::json& object, const std::string& where, const std::string& key,
                   double lo, double hi);
/// As json_number, but `fallback` when the key is absent.
double json_number_or(const nlohmann::json& object, const std::string& where,
                      const std::string& key, double lo, double hi, double fallback);
/// An integral number in [lo, hi] (2e3 counts as 2000), `fallback` when absent.
long long json_integer_or(const nlohmann::json& object, const std::string& where,
                          const std::string& key, long long lo, long long hi, long long fallback);
/// A string, `fallback` when absent.
std::string json_string_or(const nlohmann::json& object, const std::string& where,
                           const std::string& key, const std::string& fallback);
/// An array of at most `max_count` finite numbers in [lo, hi].
std::vector<double> json_numbers(const nlohmann::json& object, const std::string& where,
                                 const std::string& key, double lo, double hi,
                                 std::size_t max_count);
/// The object `object[key]`, or nullptr when absent; throws if present but not an object.
const nlohmann::json* json_object_or_null(const nlohmann::json& object, const std::string& where,
                                          const std::string& key);

/// True when the file at `path` already says what `text` says, provenance aside: for a JSON
/// document, equal without its top-level "provenance" member; for other text, equal without
/// the lines that begin with `provenance_prefix` (when not empty). Rewriting such a file would
/// change only the commit and time it names, and mark a checkout modified after a rerun of
/// the main job whose values did not change. A missing or unreadable file is not the same.
bool same_apart_from_provenance(const std::string& path, const std::string& text,
                                const std::string& provenance_prefix = "");

}  // namespace hopper
