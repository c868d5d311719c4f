#include "hopper/optim/search_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "hopper/common/errors.hpp"

namespace hopper {

const std::vector<std::string>& search_keys() {
  static const std::vector<std::string> kKeys = [] {
    std::vector<std::string> k = orbit_measure_keys();
    for (const char* extra : {"abs_floquet", "TV_a", "a_max", "LIM1", "LIM2", "LIM3",
                              "LIM1_verified", "LIM2_verified", "LIM3_verified"}) {
      k.emplace_back(extra);
    }
    return k;
  }();
  return kKeys;
}

void check_search_key(const std::string& key) {
  const auto& keys = search_keys();
  if (std::find(keys.begin(), keys.end(), key) != keys.end()) return;
  std::string known;
  for (const auto& k : keys) known += " " + k;
  throw InputError("unknown measure '" + key + "' (known:" + known + ")");
}

std::optional<int> lim_dimension(const std::string& key) {
  if (key == "LIM1") return 1;
  if (key == "LIM2") return 2;
  if (key == "LIM3") return 3;
  return std::nullopt;
}

std::optional<int> verified_lim_dimension(const std::string& key) {
  const std::string suffix = "_verified";
  if (key.size() <= suffix.size() || key.compare(key.size() - suffix.size(), suffix.size(), suffix))
    return std::nullopt;
  return lim_dimension(key.substr(0, key.size() - suffix.size()));
}

std::string to_string(Sense s) { return s == Sense::maximise ? "max" : "min"; }

Sense natural_sense(const std::string& key) {
  static const std::set<std::string> kMin = {"period", "floquet", "abs_floquet", "W_CE",
                                             "TV_a",   "a_max",   "distance"};
  return kMin.count(key) ? Sense::minimise : Sense::maximise;
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

double parse_number(const std::string& text, const std::string& context) {
  const std::string t = trim(text);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v)) {
    throw InputError(context + ": '" + t + "' is not a finite number");
  }
  return v;
}

}  // namespace

ObjectiveSpec ObjectiveSpec::parse(const std::string& text) {
  std::string key = trim(text);
  std::optional<Sense> sense;
  for (const auto& [prefix, s] :
       {std::pair<const char*, Sense>{"max:", Sense::maximise}, {"min:", Sense::minimise}}) {
    if (key.rfind(prefix, 0) == 0) {
      sense = s;
      key = trim(key.substr(4));
    }
  }
  if (key.empty()) throw InputError("empty objective name");
  if (key != "weighted" && key != "distance" && key != "improvement") check_search_key(key);
  ObjectiveSpec o;
  o.key = key;
  o.sense = sense.value_or(natural_sense(key));
  return o;
}

std::string ObjectiveSpec::label() const { return to_string(sense) + " " + key; }

std::vector<ObjectiveSpec> parse_objectives(const std::string& list) {
  std::vector<ObjectiveSpec> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    const ObjectiveSpec o = ObjectiveSpec::parse(item);
    for (const auto& p : out) {
      if (p.key == o.key) throw InputError("objective '" + o.key + "' is named twice");
    }
    out.push_back(o);
  }
  if (out.empty()) throw InputError("no objective named");
  return out;
}

Constraint Constraint::parse(const std::string& text) {
  const std::string t = trim(text);
  Constraint c;
  std::size_t pos = t.find(">=");
  if (pos != std::string::npos) {
    c.at_least = true;
  } else if ((pos = t.find("<=")) != std::string::npos) {
    c.at_least = false;
  } else {
    throw InputError("constraint '" + t + "' is not KEY>=VALUE or KEY<=VALUE");
  }
  c.key = trim(t.substr(0, pos));
  if (c.key.empty()) throw InputError("constraint '" + t + "' names no measure");
  check_search_key(c.key);
  c.bound = parse_number(t.substr(pos + 2), "constraint '" + t + "'");
  return c;
}

double Constraint::violation(double value) const {
  if (!std::isfinite(value)) return 1e3;
  const double gap = at_least ? bound - value : value - bound;
  return gap > 0 ? gap / std::max(std::abs(bound), 1e-3) : 0.0;
}

std::string Constraint::to_string() const {
  std::ostringstream os;
  os << key << (at_least ? ">=" : "<=") << bound;
  return os.str();
}

double Target::tolerance_abs() const { return relative ? tolerance * std::abs(value) : tolerance; }

double Target::deviation(double measured) const { return (measured - value) / tolerance_abs(); }

std::set<std::string> SearchSpec::needed_keys() const {
  std::set<std::string> keys;
  for (const auto& o : objectives) {
    if (o.key == "weighted") {
      for (const auto& [k, w] : weights)
        if (w != 0) keys.insert(k);
    } else if (o.key == "distance") {
      for (const auto& t : targets) keys.insert(t.key);
    } else if (o.key == "improvement") {
      for (const auto& r : reference) keys.insert(r.first);
    } else {
      keys.insert(o.key);
    }
  }
  for (const auto& c : constraints) keys.insert(c.key);
  if (smoothness != 0) keys.insert("TV_a");
  return keys;
}

std::string SearchSpec::check() const {
  if (objectives.empty()) return "at least one objective is needed";
  for (const auto& o : objectives) {
    if (o.key == "weighted" && weights.empty()) {
      return "the weighted objective needs weights (name=value,...)";
    }
    if (o.key == "distance" && targets.empty()) return "the distance objective needs targets";
    if (o.key == "improvement" && reference.empty())
      return "the improvement objective needs a reference (name=value,...)";
  }
  for (const auto& [k, r] : reference) {
    if (std::find(search_keys().begin(), search_keys().end(), k) == search_keys().end())
      return "unknown reference key '" + k + "'";
    if (!std::isfinite(r) || r == 0) return "reference value of '" + k + "' must be finite, not 0";
  }
  for (const auto& [k, w] : weights) {
    if (std::find(search_keys().begin(), search_keys().end(), k) == search_keys().end()) {
      return "unknown weight '" + k + "'";
    }
    if (!std::isfinite(w)) return "weight of '" + k + "' is not finite";
  }
  for (const auto& t : targets) {
    if (std::find(search_keys().begin(), search_keys().end(), t.key) == search_keys().end()) {
      return "unknown target '" + t.key + "'";
    }
    if (!(t.tolerance_abs() > 0) || !std::isfinite(t.value)) {
      return "target '" + t.key + "' needs a finite value and a positive tolerance";
    }
  }
  if (!(smoothness >= 0) || !std::isfinite(smoothness)) return "smoothness must be >= 0";
  if (smoothness > 0 && objectives.size() != 1) {
    return "the smoothness term applies to a single objective (use TV_a as an objective instead)";
  }
  return {};
}

void SearchSpec::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

nlohmann::json SearchSpec::to_json() const {
  nlohmann::json obj = nlohmann::json::array(), con = nlohmann::json::array(),
                 tgt = nlohmann::json::array();
  for (const auto& o : objectives) obj.push_back(o.label());
  for (const auto& c : constraints) con.push_back(c.to_string());
  for (const auto& t : targets) {
    tgt.push_back(
        {{"key", t.key}, {"value", t.value}, {"tolerance", t.tolerance}, {"relative", t.relative}});
  }
  nlohmann::json j = {{"objectives", obj}, {"constraints", con}};
  if (!weights.empty()) j["weights"] = weights;
  if (!targets.empty()) j["targets"] = tgt;
  if (!reference.empty()) j["reference"] = reference;
  if (smoothness != 0) j["smoothness"] = smoothness;
  return j;
}

double target_distance(const std::vector<Target>& targets, const MeasureValues& values) {
  double sum = 0;
  int n = 0;
  for (const auto& t : targets) {
    const auto it = values.find(t.key);
    if (it == values.end()) continue;
    const double d = t.deviation(it->second);
    sum += d * d;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

double objective_value(const ObjectiveSpec& o, const SearchSpec& spec,
                       const MeasureValues& values) {
  auto get = [&](const std::string& k) {
    const auto it = values.find(k);
    if (it == values.end()) throw InputError("measure '" + k + "' was not computed");
    return it->second;
  };
  if (o.key == "weighted") {
    double s = 0;
    for (const auto& [k, w] : spec.weights)
      if (w != 0) s += w * get(k);
    return s;
  }
  if (o.key == "distance") return target_distance(spec.targets, values);
  if (o.key == "improvement") return relative_improvement(spec.reference, values);
  return get(o.key);
}

double relative_improvement(const std::map<std::string, double>& reference,
                            const MeasureValues& values) {
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& [k, r] : reference) {
    const auto it = values.find(k);
    if (it == values.end()) throw InputError("measure '" + k + "' was not computed");
    const double gain = (it->second - r) / std::abs(r);
    worst = std::min(worst, natural_sense(k) == Sense::maximise ? gain : -gain);
  }
  return worst;
}

std::map<std::string, double> parse_weights(const std::string& text) {
  std::map<std::string, double> w;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    item = trim(item);
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("weight '" + item + "' is not name=value");
    const std::string key = trim(item.substr(0, eq));
    check_search_key(key);
    w[key] = parse_number(item.substr(eq + 1), "weight '" + item + "'");
  }
  if (w.empty()) throw InputError("weights need at least one name=value");
  return w;
}

}  // namespace hopper
