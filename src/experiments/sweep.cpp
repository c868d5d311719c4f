#include "hopper/experiments/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/version.hpp"

namespace hopper {

double GridAxis::value(int i) const {
  if (i == points - 1) return hi;
  return lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(points - 1);
}

std::string GridAxis::check() const {
  const auto& names = Parameters::names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    return "unknown parameter '" + name + "' (names: l0 m g Fmax lopt w vmax K N k mu)";
  if (!std::isfinite(lo) || !std::isfinite(hi))
    return "grid of " + name + ": bounds must be finite";
  if (!(lo < hi)) return "grid of " + name + ": lo must be below hi";
  if (points < 2) return "grid of " + name + ": at least 2 points are needed";
  if (points > 10000000) return "grid of " + name + ": at most 1e7 points per axis";
  return {};
}

GridAxis GridAxis::parse(const std::string& text) {
  const std::string form = "expected name=lo:hi:points, e.g. Fmax=1500:3000:31";
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("malformed grid '" + text + "' (" + form + ")");
  GridAxis a;
  a.name = text.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream rest(text.substr(eq + 1));
  for (std::string part; std::getline(rest, part, ':');) parts.push_back(part);
  if (parts.size() != 3) throw InputError("malformed grid '" + text + "' (" + form + ")");
  try {
    std::size_t n1 = 0, n2 = 0, n3 = 0;
    a.lo = std::stod(parts[0], &n1);
    a.hi = std::stod(parts[1], &n2);
    const long long pts = std::stoll(parts[2], &n3);
    if (n1 != parts[0].size() || n2 != parts[1].size() || n3 != parts[2].size())
      throw std::invalid_argument("trailing characters");
    a.points = static_cast<int>(std::clamp<long long>(pts, -1, 100000000));
  } catch (const std::exception&) {
    throw InputError("malformed grid '" + text + "' (" + form + ")");
  }
  const std::string e = a.check();
  if (!e.empty()) throw InputError(e);
  return a;
}

nlohmann::json GridAxis::to_json() const {
  return {{"name", name}, {"lo", lo}, {"hi", hi}, {"points", points}};
}

std::string to_string(SweepController c) {
  switch (c) {
    case SweepController::symmetric:
      return "symmetric";
    case SweepController::profile:
      return "profile";
    case SweepController::ga:
      return "ga";
  }
  return "?";
}

SweepController parse_sweep_controller(const std::string& s) {
  if (s == "symmetric") return SweepController::symmetric;
  if (s == "profile") return SweepController::profile;
  if (s == "ga") return SweepController::ga;
  throw InputError("unknown controller '" + s + "' (expected symmetric, profile or ga)");
}

void SweepOptions::set_controller(const std::string& kind, const std::string& profile,
                                  bool redesign) {
  controller = with_field("controller", [&] { return parse_sweep_controller(kind); });
  if (!profile.empty()) {
    if (controller == SweepController::ga)
      throw InputError("profile", "a profile file and the ga controller exclude each other");
    controller = SweepController::profile;
  } else if (controller == SweepController::profile) {
    throw InputError("controller", "the profile controller needs a profile file");
  }
  if (redesign && controller != SweepController::profile)
    throw InputError("redesign", "a redesign needs a profile file (a symmetric profile)");
  profile_path = profile;
  reading = redesign ? ProfileReading::redesign : ProfileReading::frozen;
}

std::size_t SweepOptions::size() const {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= static_cast<std::size_t>(std::max(a.points, 0));
  return n;
}

std::vector<double> SweepOptions::values(std::size_t k) const {
  std::vector<double> v(axes.size());
  for (std::size_t d = axes.size(); d-- > 0;) {
    const auto n = static_cast<std::size_t>(axes[d].points);
    v[d] = axes[d].value(static_cast<int>(k % n));
    k /= n;
  }
  return v;
}

std::vector<std::string> SweepOptions::measure_columns() const {
  std::vector<std::string> c = orbit_measure_keys();
  if (controller == SweepController::symmetric) {
    c.push_back("kappa");
    c.push_back("y0");
  }
  for (int d : lim) c.push_back("LIM" + std::to_string(d));
  for (int d : lim) c.push_back("LIM" + std::to_string(d) + "_verified");
  return c;
}

std::string SweepOptions::check() const {
  if (axes.empty() || axes.size() > 2) return "a sweep needs one or two grid axes";
  for (const auto& a : axes) {
    const std::string e = a.check();
    if (!e.empty()) return e;
  }
  if (axes.size() == 2 && axes[0].name == axes[1].name)
    return "the two grid axes must vary different parameters";
  for (const auto& [name, value] : overrides.parameters) {
    (void)value;
    for (const auto& a : axes)
      if (a.name == name) return "parameter " + name + " is both swept and fixed";
  }
  const double total = static_cast<double>(axes[0].points) *
                       (axes.size() == 2 ? static_cast<double>(axes[1].points) : 1.0);
  if (total > static_cast<double>(max_points) && !allow_large)
    return "the grid has " + std::to_string(static_cast<long long>(total)) + " points (more than " +
           std::to_string(max_points) + "); confirm to run it";
  if (total > 1e9) return "the grid has more than 1e9 points";
  if (controller == SweepController::profile && profile_path.empty())
    return "the profile controller needs a profile file";
  if (controller != SweepController::profile && !profile_path.empty())
    return "a profile file is only used by the profile controller";
  if (range && !(range->second > range->first)) return "the height range must have lo < hi";
  try {
    check_heights();
  } catch (const InputError& e) {
    return e.what();
  }
  if (scan_points < 2 || scan_points > 100000) return "scan points must lie in [2, 100000]";
  for (int d : lim)
    if (d < 1 || d > 3) return "LIM dimensions are 1, 2 or 3";
  if (controller == SweepController::ga) {
    const std::string e = ga.check();
    if (!e.empty()) return e;
  }
  return {};
}

void SweepOptions::check_heights() const {
  // l0 over the grid: the base's (with overrides) unless l0 itself is swept.
  double l0_lo = overrides.apply(base).parameters.l0, l0_hi = l0_lo;
  for (const auto& a : axes)
    if (a.name == "l0") l0_lo = std::min(a.lo, a.hi), l0_hi = std::max(a.lo, a.hi);
  if (y0 && !(*y0 > l0_hi && *y0 <= l0_lo + kMaxApexRise))
    throw InputError("y0", "the apex height must lie in (l0, l0 + " + short_number(kMaxApexRise) +
                               " m] at every grid point (got " + short_number(*y0) + " m)");
  if (range && !(range->first > l0_hi))
    throw InputError("range", "the heights must lie above l0 = " + short_number(l0_hi) +
                                  " m at every grid point (apex heights are in flight)");
}

void SweepOptions::validate() const {
  check_heights();  // first: its errors name their field
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

void SweepOptions::check_profile_file() const {
  if (controller != SweepController::profile) return;
  if (is_csv_path(profile_path))
    load_activation_csv(profile_path);
  else
    read_profile_file(profile_path);
}

std::vector<SweepRow> sweep_rows(const SweepPoint& p) {
  SweepRow point_row;
  point_row.point = p.index;
  point_row.values = p.values;
  point_row.status = p.status;
  if (p.fixed_points.empty()) return {point_row};
  std::vector<SweepRow> rows;
  for (std::size_t i = 0; i < p.fixed_points.size(); ++i) {
    const SweepFixedPoint& f = p.fixed_points[i];
    SweepRow r = point_row;
    r.fixed_point = static_cast<int>(i);
    r.y_star = f.y;
    r.stable = f.stable;
    r.columns = f.values;
    r.status = f.analysed ? p.status : "no_analysis";
    rows.push_back(std::move(r));
  }
  return rows;
}

nlohmann::json SweepOptions::to_json() const {
  nlohmann::json ax = nlohmann::json::array();
  for (const auto& a : axes) ax.push_back(a.to_json());
  nlohmann::json ov = nlohmann::json::object();
  if (overrides.fl) ov["fl"] = hopper::to_string(*overrides.fl);
  if (overrides.fv) ov["fv"] = hopper::to_string(*overrides.fv);
  nlohmann::json params = nlohmann::json::array();
  for (const auto& [n, v] : overrides.parameters) params.push_back({n, v});
  ov["parameters"] = params;
  nlohmann::json j = {{"format", "hopper-sweep"},
                      {"format_version", 1},
                      {"version", kVersion},
                      {"base_system", hopper::to_json(base)},
                      {"overrides", ov},
                      {"axes", ax},
                      {"controller", hopper::to_string(controller)},
                      {"seed", seed},
                      {"scan_points", scan_points},
                      {"lim", lim},
                      {"columns", measure_columns()}};
  if (controller == SweepController::profile) {
    j["profile"] = profile_path;
    j["reading"] = reading == ProfileReading::frozen ? "frozen" : "redesign";
  }
  if (y0) j["y0"] = *y0;
  if (range) j["range"] = {range->first, range->second};
  if (!lim.empty()) {
    j["lim_options"] = {{"cells", lim_options.cells},
                        {"iterations", lim_options.iterations ? *lim_options.iterations : -1}};
  }
  if (controller == SweepController::ga) {
    nlohmann::json g = ga.to_json();
    g.erase("seed");
    g.erase("threads");
    j["ga"] = g;
  }
  return j;
}

namespace {

/// FNV-1a, 64 bit: a stable digest (std::hash is not stable across builds).
std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

std::string SweepOptions::fingerprint() const {
  std::uint64_t h = fnv1a(to_json().dump());
  if (controller == SweepController::profile) {
    std::ifstream in(profile_path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    h = fnv1a(bytes.str(), h);
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string SweepPoint::brief() const {
  std::ostringstream s;
  s << "point " << index << ": " << status << ", " << fixed_points.size() << " fixed point(s)";
  if (!message.empty()) s << " (" << message << ")";
  return s.str();
}

nlohmann::json to_json(const SweepPoint& p) {
  nlohmann::json fps = nlohmann::json::array();
  for (const auto& f : p.fixed_points)
    fps.push_back(
        {{"y", f.y}, {"stable", f.stable}, {"analysed", f.analysed}, {"values", f.values}});
  return {{"point", p.index},   {"values", p.values},   {"termination", to_string(p.termination)},
          {"status", p.status}, {"message", p.message}, {"fixed_points", fps}};
}

SweepPoint sweep_point_from_json(const nlohmann::json& j) {
  try {
    SweepPoint p;
    p.index = j.at("point").get<std::size_t>();
    p.values = j.at("values").get<std::vector<double>>();
    const std::string t = j.at("termination").get<std::string>();
    p.termination = t == "converged"        ? Termination::converged
                    : t == "no_convergence" ? Termination::no_convergence
                    : t == "interrupted"    ? Termination::interrupted
                                            : Termination::failure;
    p.status = j.at("status").get<std::string>();
    p.message = j.at("message").get<std::string>();
    for (const auto& f : j.at("fixed_points")) {
      SweepFixedPoint fp;
      fp.y = f.at("y").get<double>();
      fp.stable = f.at("stable").get<bool>();
      fp.analysed = f.at("analysed").get<bool>();
      fp.values = f.at("values").get<std::map<std::string, double>>();
      p.fixed_points.push_back(std::move(fp));
    }
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("malformed sweep point record: ") + e.what());
  }
}

unsigned sweep_point_seed(unsigned master, std::size_t k) {
  return derive_seed(master, static_cast<unsigned>(k));
}

namespace {

/// The controller at one grid point, or why there is none.
struct PointController {
  std::optional<Controller> controller;
  std::string why;
};

PointController point_controller(const SweepOptions& o, const SystemOverrides& at_point,
                                 unsigned seed) {
  PointController out;
  try {
    switch (o.controller) {
      case SweepController::symmetric:
        out.controller = symmetric_controller(at_point.apply(o.base), o.y0);
        break;
      case SweepController::profile:
        out.controller = controller_from_file(o.profile_path, at_point, o.base, o.y0, o.reading);
        break;
      case SweepController::ga: {
        const SystemSpec system = at_point.apply(o.base);
        const HopperModel model = system.model();
        GeneticSearchOptions ga = o.ga;
        ga.seed = seed;
        ga.threads = 1;  // the scheduler runs points in parallel
        ga.progress = nullptr;
        const GeneticSearchResult r = genetic_search(model, ga);
        if (!r.ok() || !r.champion) {
          out.why = "GA: " + r.message;
          return out;
        }
        Controller c;
        c.system = system;
        c.model = std::make_shared<HopperModel>(model);
        c.activation = r.champion;
        c.label = "GA baseline " + model.name();
        c.start_height = r.analysis.measures.y_max;
        out.controller = std::move(c);
        break;
      }
    }
  } catch (const ComputationError& e) {
    out.why = e.what();
  } catch (const InputError& e) {  // e.g. a_S cannot be rebuilt on this point's system
    out.why = e.what();
  }
  return out;
}

void put_measures(const OrbitAnalysis& an, SweepFixedPoint& fp) {
  fp.analysed = true;
  fp.y = an.measures.y_max;
  fp.stable = an.measures.stable();
  for (const auto& [k, v] : measure_values(an.measures)) fp.values[k] = v;
}

}  // namespace

SweepPoint compute_sweep_point(const SweepOptions& o, std::size_t k) {
  o.validate();
  SweepPoint p;
  p.index = k;
  p.values = o.values(k);
  SystemOverrides at_point = o.overrides;
  for (std::size_t d = 0; d < o.axes.size(); ++d)
    at_point.parameters.emplace_back(o.axes[d].name, p.values[d]);
  const unsigned seed = sweep_point_seed(o.seed, k);

  PointController pc = point_controller(o, at_point, seed);
  if (!pc.controller) {
    p.status = "no_controller";
    p.fail(pc.why);
    return p;
  }
  const Controller& c = *pc.controller;
  const double l0 = c.system.parameters.l0;
  const auto [lo, hi] =
      o.range ? *o.range : default_return_map_range(c.system.parameters, c.start_height);

  // The controller's own orbit (as `hopper analyze` finds it), then every other fixed point
  // of the return map in the range.
  const OrbitAnalysis primary = analyze_orbit(*c.model, *c.activation, c.start_height);
  std::vector<FixedPoint> found;
  if (hi > lo && lo > l0) found = find_fixed_points(*c.model, *c.activation, lo, hi, o.scan_points);
  bool primary_listed = false;
  for (const FixedPoint& f : found) {
    if (!f.ok()) continue;
    SweepFixedPoint fp;
    fp.y = f.y;
    if (primary.ok() && std::abs(f.y - primary.measures.y_max) < 1e-7) {
      if (primary_listed) continue;
      put_measures(primary, fp);
      primary_listed = true;
    } else {
      const OrbitAnalysis an = analyze_orbit(*c.model, *c.activation, f.y);
      if (an.ok()) put_measures(an, fp);
    }
    p.fixed_points.push_back(std::move(fp));
  }
  if (primary.ok() && !primary_listed) {
    SweepFixedPoint fp;
    put_measures(primary, fp);
    p.fixed_points.push_back(std::move(fp));
  }
  std::sort(p.fixed_points.begin(), p.fixed_points.end(),
            [](const SweepFixedPoint& a, const SweepFixedPoint& b) { return a.y < b.y; });

  for (SweepFixedPoint& fp : p.fixed_points) {
    if (!fp.analysed) continue;
    if (o.controller == SweepController::symmetric) {
      fp.values["kappa"] = c.design["kappa"].get<double>();
      fp.values["y0"] = c.design["y0"].get<double>();
    }
    if (!fp.stable || o.lim.empty()) continue;
    LimOptions lo_opt = o.lim_options;
    lo_opt.seed = seed;
    lo_opt.progress = nullptr;
    // DynIn (the paper's procedure) and the verified LIM (docs/lim.md) of every dimension.
    const LimMeasures lims = compute_lim_measures(*c.model, *c.activation, fp.y, o.lim, lo_opt,
                                                  /*verified=*/true, /*basin_stability=*/false);
    for (const auto& [key, v] : lims.values) fp.values[key] = v;
    if (!lims.message.empty()) p.message += (p.message.empty() ? "" : "; ") + lims.message;
  }
  if (p.fixed_points.empty()) p.status = "no_fixed_point";
  p.termination = Termination::converged;
  return p;
}

}  // namespace hopper
