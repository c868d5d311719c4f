#include "hopper/model/parameters.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {
namespace {

double* field(Parameters& p, const std::string& name) {
  if (name == "l0") return &p.l0;
  if (name == "m") return &p.m;
  if (name == "g") return &p.g;
  if (name == "Fmax") return &p.Fmax;
  if (name == "lopt") return &p.lopt;
  if (name == "w") return &p.w;
  if (name == "vmax") return &p.vmax;
  if (name == "K") return &p.K;
  if (name == "N") return &p.N;
  if (name == "k") return &p.k;
  if (name == "mu") return &p.mu;
  return nullptr;
}

std::string known_names() {
  std::string s;
  for (const auto& n : Parameters::names()) s += (s.empty() ? "" : " ") + n;
  return s;
}

}  // namespace

const std::vector<std::string>& Parameters::names() {
  static const std::vector<std::string> kNames = {"l0",   "m", "g", "Fmax", "lopt", "w",
                                                  "vmax", "K", "N", "k",    "mu"};
  return kNames;
}

double Parameters::hill_curvature() const {
  return std::log(0.8) / std::pow(std::abs((l0 - lopt) / w), 3);
}

void Parameters::validate() const {
  for (const auto& n : names()) {
    if (!std::isfinite(get(n))) throw InputError("parameter " + n + " is not a finite number");
  }
  const std::pair<const char*, double> positive[] = {{"l0", l0},     {"m", m}, {"g", g},
                                                     {"Fmax", Fmax}, {"w", w}, {"K", K},
                                                     {"N", N},       {"k", k}, {"lopt", lopt}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0)) {
      std::ostringstream os;
      os << "parameter " << name << " must be positive (got " << value << ")";
      throw InputError(os.str());
    }
  }
  if (!(vmax < 0)) {
    std::ostringstream os;
    os << "parameter vmax must be negative (paper convention, Table 1: -3.5 m/s; got " << vmax
       << ")";
    throw InputError(os.str());
  }
  if (!(mu >= 0)) throw InputError("parameter mu must be non-negative");
  if (lopt == l0)
    throw InputError(
        "parameter lopt must differ from l0 (the Hill f_l curvature "
        "is fixed by f_l(l0) = 0.8)");
  // Physical ranges (docs/robustness.md, "Table 1 parameters"): outside them the dynamics
  // overflow or underflow (m = 1e-300, Fmax = 1e308) and a run would fail for a reason that
  // is not the model's.
  struct Range {
    const char* name;
    double value, lo, hi;
    const char* unit;
  };
  const Range ranges[] = {{"l0", l0, 0.01, 100, " m"},    {"m", m, 1e-3, 1e4, " kg"},
                          {"g", g, 0.1, 100, " m/s^2"},   {"Fmax", Fmax, 1, 1e6, " N"},
                          {"w", w, 0.01, 10, ""},         {"vmax", vmax, -100, -0.01, " m/s"},
                          {"K", K, 0.01, 100, ""},        {"N", N, 0.01, 100, ""},
                          {"k", k, 1e-3, 1e3, " 1/m"},    {"mu", mu, 0, 100, " s/m"},
                          {"lopt", lopt, 0.01, 100, " m"}};
  for (const Range& r : ranges) {
    if (r.value >= r.lo && r.value <= r.hi) continue;
    std::ostringstream os;
    os << "parameter " << r.name << " must lie in [" << r.lo << ", " << r.hi << "]" << r.unit;
    os << " (got " << r.value << ")";
    throw InputError(os.str());
  }
  if (!std::isfinite(hill_curvature()))
    throw InputError(
        "parameter lopt is too close to l0 (the Hill f_l curvature fixed by f_l(l0) = 0.8 is "
        "not a finite number)");
}

void Parameters::set(const std::string& name, double value) {
  double* f = field(*this, name);
  if (!f)
    throw InputError("unknown parameter " + quote_input(name) + " (known: " + known_names() + ")");
  *f = value;
}

double Parameters::get(const std::string& name) const {
  double* f = field(const_cast<Parameters&>(*this), name);
  if (!f)
    throw InputError("unknown parameter " + quote_input(name) + " (known: " + known_names() + ")");
  return *f;
}

std::pair<std::string, double> Parameters::parse_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("a parameter assignment expects name=value, got " + quote_input(assignment));
  }
  const std::string name = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  Parameters{}.set(name, 0.0);  // unknown name -> InputError naming the known ones
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(value)) {
    throw InputError("parameter " + name + ": " + quote_input(text) + " is not a finite number");
  }
  return {name, value};
}

std::vector<std::pair<std::string, double>> Parameters::assignments(const nlohmann::json& object) {
  if (!object.is_object()) throw InputError("parameter config must be a JSON object");
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, value] : object.items()) {
    if (!value.is_number())
      throw InputError("parameter " + name + " is not a number (got " + describe_json(value) + ")");
    Parameters{}.set(name, 0.0);  // unknown name -> InputError naming the known ones
    out.emplace_back(name, value.get<double>());
  }
  return out;
}

void Parameters::apply_assignment(const std::string& assignment) {
  const auto [name, value] = parse_assignment(assignment);
  set(name, value);
}

void Parameters::apply_json(const nlohmann::json& object) {
  for (const auto& [name, value] : assignments(object)) set(name, value);
}

nlohmann::json Parameters::to_json() const {
  nlohmann::json j;
  for (const auto& n : names()) j[n] = get(n);
  return j;
}

}  // namespace hopper
