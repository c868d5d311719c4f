#include "hopper/experiments/orbit_request.hpp"

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/seeds.hpp"

namespace hopper {
const FieldTable<AnalyzeRequest>& AnalyzeRequest::fields() {
  using R = AnalyzeRequest;
  static const FieldTable<R> table = {
      {"lim", "--lim", FieldType::flag, &R::lim, "add LIM1-3 (Table 3 settings)"},
      {"seed", "--seed", FieldType::integer, &R::seed, "seed of the LIM runs", "", 0,
       static_cast<double>(kMaxSeed)},
  };
  return table;
}

const CommandDoc& AnalyzeRequest::doc() {
  static const CommandDoc d{
      "analyze", "periodic orbit, Floquet multipliers and measures",
      "The periodic orbit of a controller (a fixed point y* of the apex return map), its Floquet\n"
      "multipliers (monodromy with saltation at every event) and every measure of the paper.\n",
      "a dict with the report's keys: controller, system, activation (kind), multipliers (a\n"
      "NumPy complex array of all three Floquet multipliers), y_max [m], frequency [Hz], period\n"
      "[s], floquet [1] (the non-trivial multiplier mu), C_EL [1] (eq. 4), W_CE [J] (eq. 22),\n"
      "P_H [1] (eq. 21), P_W [1] (eq. 23), TV_a, a_max, stable (|mu| < 1 - 1e-6), LIM1-3 with\n"
      "lim, and kappa, y0 for an a_S designed in this call or by hopper.symmetric.\n"
      "\nExample\n  s = hopper.System(\"hill\", \"hill\")\n"
      "  hopper.analyze(s, hopper.symmetric(s)[\"profile\"])[\"floquet\"]   # 0.7486...\n"};
  return d;
}

const FieldTable<SymmetricRequest>& SymmetricRequest::fields() {
  using R = SymmetricRequest;
  static const FieldTable<R> table = {
      {"out", "--out", FieldType::text, &R::out, "save the profile as JSON"},
      {"lim", "--lim", FieldType::flag, &R::lim, "add LIM1-3 (Table 3 settings)"},
      {"seed", "--seed", FieldType::integer, &R::seed, "seed of the LIM runs", "", 0,
       static_cast<double>(kMaxSeed)},
  };
  return table;
}

const CommandDoc& SymmetricRequest::doc() {
  static const CommandDoc d{
      "symmetric", "design the symmetric activation a_S and report its measures",
      "Designs the symmetric controller a_S of a system (section 2.2: kappa by bracketing as the\n"
      "smallest kappa with max a_S <= 1, y0 maximising P_H (eq. 21) unless given) and reports\n"
      "its orbit; out saves the profile for the other commands.\n",
      "a dict with the report's keys: system, kappa [1], y0 [m], a_max [1], y_max [m], frequency\n"
      "[Hz], period [s], floquet [1], C_EL [1], W_CE [J], P_H [1], P_W, stable, LIM1-3 with lim,\n"
      "profile (the file, when saved); and in Python \"profile\": the designed hopper.Profile.\n"
      "ValueError for bad input, RuntimeError when no admissible design or orbit exists.\n"};
  return d;
}

void SymmetricRequest::check() const {
  check_fields(*this, fields());
  if (!out.empty()) with_field("out", [&] { check_output_path(out); });
}

OrbitReport run_analyze(const Controller& c, const AnalyzeRequest& request) {
  check_fields(request, AnalyzeRequest::fields());
  return analyze_report(c, request.lim, request.seed);
}

OrbitReport run_symmetric(const Controller& c, const SymmetricRequest& request) {
  request.check();
  OrbitReport report = symmetric_report(c, request.lim, request.seed);
  if (!request.out.empty()) {
    save_profile(request.out, *c.activation, c.system, {{"generator", "hopper symmetric"}},
                 to_json(report.analysis.measures));
    report.json["profile"] = request.out;
  }
  return report;
}

}  // namespace hopper
