#include "hopper/activation/tabulated_profile.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

TabulatedProfile::TabulatedProfile(std::vector<double> t, std::vector<double> a,
                                   Interpolation interpolation, Extension extension,
                                   std::string source)
    : Activation(t.size() >= 2 && t.front() < t.back() ? t.front() : 0.0,
                 t.size() >= 2 && t.front() < t.back() ? t.back() : 1.0, extension),
      source_(std::move(source)) {
  try {
    curve_ = InterpolatedCurve(std::move(t), std::move(a), interpolation);
  } catch (const InputError& e) {
    throw InputError(std::string("tabulated ") + e.what());
  }
  nodes_inside_.assign(curve_.times().begin() + 1, curve_.times().end() - 1);
  kinks_ = curve_.interior_kinks();
  set_curve(curve_.piecewise(), /*clamp=*/true);
}

nlohmann::json TabulatedProfile::to_json() const {
  nlohmann::json j = window_json();
  j["kind"] = kind();
  j["points"] = {{"t_s", times()}, {"a", values()}};
  j["interpolation"] = to_string(interpolation());
  j["end_slopes"] = end_slope_rule(interpolation());
  if (!source_.empty()) j["source"] = source_;
  return j;
}

std::shared_ptr<TabulatedProfile> TabulatedProfile::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("tabulated activation must be an object");
  const nlohmann::json* p = json_object_or_null(j, "activation", "points");
  if (!p) throw InputError("activation.points must be an object with arrays t_s and a");
  std::vector<double> t =
      json_numbers(*p, "activation.points", "t_s", -kMaxTableTime, kMaxTableTime, kMaxTablePoints);
  std::vector<double> a = json_numbers(*p, "activation.points", "a", 0.0, 1.0, kMaxTablePoints);
  const Interpolation interp =
      parse_interpolation(json_string_or(j, "activation", "interpolation", "linear"));
  const Extension ext = parse_extension(json_string_or(j, "activation", "extension", "hold"));
  const std::string source = j.contains("source") && j["source"].is_string()
                                 ? j["source"].get<std::string>()
                                 : std::string();
  return std::make_shared<TabulatedProfile>(std::move(t), std::move(a), interp, ext, source);
}

namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

CsvTable parse_activation_csv(std::string_view text, const std::string& source) {
  auto fail = [&](int line, const std::string& why) -> InputError {
    return InputError(source + ":" + std::to_string(line) + ": " + why);
  };
  constexpr std::string_view bom = "\xEF\xBB\xBF";
  if (text.substr(0, bom.size()) == bom) text.remove_prefix(bom.size());
  CsvTable table;
  int line_no = 0;
  int col_t = -1, col_a = -1;
  std::size_t n_cols = 0;
  bool have_header = false;
  while (!text.empty()) {
    const std::size_t eol = std::min(text.find('\n'), text.size());
    std::string raw(text.substr(0, eol));
    text.remove_prefix(std::min(eol + 1, text.size()));
    ++line_no;
    if (raw.size() > 4096)
      throw fail(line_no,
                 "line longer than 4096 bytes (not a CSV text file?): " + quote_input(raw));
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = split_fields(line);
    if (!have_header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        // "t" as every CSV of hopper's names it (a trajectory's t and a columns are a
        // profile); "t_s", the older spelling, still read.
        if (fields[i] == "t" || fields[i] == "t_s") col_t = static_cast<int>(i);
        if (fields[i] == "a") col_a = static_cast<int>(i);
      }
      if (col_t < 0 || col_a < 0) {
        throw fail(line_no,
                   "the header must name the columns t and a (found " + quote_input(line) + ")");
      }
      n_cols = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() < n_cols) {
      throw fail(line_no, "expected " + std::to_string(n_cols) + " columns, found " +
                              std::to_string(fields.size()));
    }
    auto number = [&](int col, const char* name) {
      const std::string& f = fields[static_cast<std::size_t>(col)];
      char* end = nullptr;
      const double v = f.empty() ? 0.0 : std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size()) {
        throw fail(line_no,
                   std::string("column ") + name + ": " + quote_input(f) + " is not a number");
      }
      if (!std::isfinite(v) || std::abs(v) > kMaxTableTime) {
        throw fail(line_no, std::string("column ") + name + ": " + quote_input(f) +
                                " is not a finite number of at most 1e6");
      }
      return v;
    };
    const double t = number(col_t, "t");
    const double a = number(col_a, "a");
    if (a < 0 || a > 1) {
      throw fail(line_no, "activation a = " + short_number(a) + " is outside [0, 1]");
    }
    if (!table.t.empty() && !(t - table.t.back() >= kMinPointSpacing)) {
      throw fail(line_no, "times must increase by at least 1e-9 s (t = " + short_number(t) +
                              " after " + short_number(table.t.back()) + ")");
    }
    if (table.t.size() >= kMaxTablePoints)
      throw fail(line_no, "more than " + std::to_string(kMaxTablePoints) + " data rows");
    table.t.push_back(t);
    table.a.push_back(a);
  }
  if (!have_header)
    throw InputError(source + ": empty file (a header t,a and data rows are needed)");
  if (table.t.size() < 2) {
    throw InputError(source + ": at least two data rows are needed, found " +
                     std::to_string(table.t.size()));
  }
  return table;
}

CsvTable read_activation_csv(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError("cannot open activation CSV " + quote_input(path) + ": " +
                     std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError("activation CSV " + quote_input(path) + " is not a regular file");
  if (static_cast<std::size_t>(st.st_size) > kJsonMaxBytes)
    throw InputError("activation CSV " + quote_input(path) + " is larger than " +
                     std::to_string(kJsonMaxBytes >> 20) + " MB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open activation CSV " + quote_input(path));
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parse_activation_csv(text, path);
}

std::shared_ptr<TabulatedProfile> load_activation_csv(const std::string& path,
                                                      Interpolation interpolation,
                                                      Extension extension) {
  CsvTable table = read_activation_csv(path);
  try {
    return std::make_shared<TabulatedProfile>(std::move(table.t), std::move(table.a), interpolation,
                                              extension, path);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

bool is_csv_path(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".csv";
}

}  // namespace hopper
