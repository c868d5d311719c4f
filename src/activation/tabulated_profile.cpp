#include "hopper/activation/tabulated_profile.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hopper/common/errors.hpp"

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
  kinks_.assign(curve_.times().begin() + 1, curve_.times().end() - 1);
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
  if (!j.is_object() || !j.contains("points") || !j["points"].is_object()) {
    throw InputError("tabulated activation needs an object \"points\" with arrays t_s and a");
  }
  const auto& p = j["points"];
  auto numbers = [&](const char* key) {
    if (!p.contains(key) || !p[key].is_array()) {
      throw InputError(std::string("tabulated activation: \"points.") + key +
                       "\" must be an array");
    }
    std::vector<double> v;
    for (const auto& x : p[key]) {
      if (!x.is_number()) {
        throw InputError(std::string("tabulated activation: \"points.") + key +
                         "\" must hold numbers");
      }
      v.push_back(x.get<double>());
    }
    return v;
  };
  Interpolation interp = Interpolation::linear;
  if (j.contains("interpolation")) {
    if (!j["interpolation"].is_string())
      throw InputError("tabulated activation: bad \"interpolation\"");
    interp = parse_interpolation(j["interpolation"].get<std::string>());
  }
  Extension ext = Extension::hold;
  if (j.contains("extension")) {
    if (!j["extension"].is_string()) throw InputError("tabulated activation: bad \"extension\"");
    ext = parse_extension(j["extension"].get<std::string>());
  }
  std::string source =
      j.contains("source") && j["source"].is_string() ? j["source"].get<std::string>() : "";
  return std::make_shared<TabulatedProfile>(numbers("t_s"), numbers("a"), interp, ext, source);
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

CsvTable read_activation_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw InputError("activation CSV '" + path + "' is not a regular file");
  }
  std::ifstream in(path);
  if (!in) throw InputError("cannot open activation CSV '" + path + "'");
  auto fail = [&](int line, const std::string& why) -> InputError {
    return InputError(path + ":" + std::to_string(line) + ": " + why);
  };
  CsvTable table;
  std::string raw;
  int line_no = 0;
  int col_t = -1, col_a = -1;
  std::size_t n_cols = 0;
  bool have_header = false;
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = split_fields(line);
    if (!have_header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "t_s") col_t = static_cast<int>(i);
        if (fields[i] == "a") col_a = static_cast<int>(i);
      }
      if (col_t < 0 || col_a < 0) {
        throw fail(line_no, "the header must name the columns t_s and a (found '" + line + "')");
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
      errno = 0;
      const double v = f.empty() ? 0.0 : std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size()) {
        throw fail(line_no, std::string("column ") + name + ": '" + f + "' is not a number");
      }
      if (!std::isfinite(v)) {
        throw fail(line_no, std::string("column ") + name + ": '" + f + "' is not finite");
      }
      return v;
    };
    const double t = number(col_t, "t_s");
    const double a = number(col_a, "a");
    if (a < 0 || a > 1) {
      std::ostringstream os;
      os << "activation a = " << a << " is outside [0, 1]";
      throw fail(line_no, os.str());
    }
    if (!table.t.empty() && !(t > table.t.back())) {
      std::ostringstream os;
      os << "times must be strictly increasing (t_s = " << t << " after " << table.t.back() << ")";
      throw fail(line_no, os.str());
    }
    table.t.push_back(t);
    table.a.push_back(a);
  }
  if (!have_header)
    throw InputError(path + ": empty file (a header t_s,a and data rows are needed)");
  if (table.t.size() < 2) {
    throw InputError(path + ": at least two data rows are needed, found " +
                     std::to_string(table.t.size()));
  }
  return table;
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
