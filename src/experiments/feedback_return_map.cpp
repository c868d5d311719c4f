#include "hopper/experiments/feedback_return_map.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"

namespace hopper {

namespace {

/// Bisection steps refining a sign change of P(y) - y between two scan heights: 2^-50 of a grid
/// cell, below the returns' own accuracy.
constexpr int kCrossingBisections = 50;

}  // namespace

ReturnMapRun run_feedback_return_map(const FeedbackSetup& setup, const ReturnMapRequest& request) {
  check_fields(request, ReturnMapRequest::fields());
  if (request.enclose)
    throw InputError("enclose",
                     "the proven enclosure covers feed-forward profiles only (docs/proof.md)");
  if (request.wide_lanes) throw InputError("wide_lanes", "lanes run feed-forward returns only");
  if (!request.out.empty()) with_field("out", [&] { check_output_path(request.out); });
  const FeedbackOrbit orbit = setup_orbit(setup);
  ReturnMapRun run;
  std::tie(run.lo, run.hi) = return_map_heights(request, setup.model->params(), orbit.apex.y);
  const bool two = setup.controller.dynamics;
  const double a_slice = orbit.apex.a;
  const std::size_t n = static_cast<std::size_t>(request.points);
  std::vector<double> y(n), next(n), next_a(n), period(n);
  std::vector<std::string> status(n);
  std::vector<FeedbackHop> hops(n);
  for (std::size_t i = 0; i < n; ++i)
    y[i] = n > 1 ? run.lo + (run.hi - run.lo) * static_cast<double>(i) / (n - 1) : run.lo;
  const auto hop_at = [&](double height) {
    return feedback_apex_return(*setup.model, setup.controller, {height, a_slice});
  };
  parallel_for(n, 0, [&](std::size_t i) { hops[i] = hop_at(y[i]); });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const FeedbackHop& h = hops[i];
    next[i] = h.ok() ? h.next.y : nan;
    next_a[i] = h.ok() ? h.next.a : nan;
    period[i] = h.ok() ? h.duration : nan;
    status[i] = to_string(h.status);
  }
  // Where the scanned P(y) - y changes sign between neighbouring heights that both return.
  nlohmann::json crossings = nlohmann::json::array();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (!hops[i].ok() || !hops[i + 1].ok()) continue;
    double a = y[i], b = y[i + 1], fa = next[i] - a;
    const double fb = next[i + 1] - b;
    if (!(fa * fb < 0)) continue;
    bool ok = true;
    for (int k = 0; k < kCrossingBisections && ok; ++k) {
      const double m = 0.5 * (a + b);
      const FeedbackHop h = hop_at(m);
      ok = h.ok();
      if (!ok) break;
      const double fm = h.next.y - m;
      if (fm * fa > 0) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    if (ok) crossings.push_back(0.5 * (a + b));
  }
  run.report = {{"controller", setup.label},
                {"kind", to_string(setup.controller.kind)},
                {"system", to_json(setup.system)},
                {"feedback", setup.controller.to_json()},
                {"range", {run.lo, run.hi}},
                {"points", request.points},
                {"section", two ? "y at a = a*" : "y"},
                {"y_star", orbit.apex.y},
                {"multipliers", multipliers_json(orbit.multipliers)},
                {"abs_floquet", orbit.spectral_radius()},
                {"stable", orbit.spectral_radius() < 1.0},
                {"crossings", crossings},
                {"out", request.out}};
  if (two) run.report["a_star"] = a_slice;
  ReportTable table{{n}, {{"y", "m", y}, {"next_apex", "m", next}}};
  if (two) table.columns.push_back({"next_a", "", next_a});
  table.columns.push_back({"period", "s", period});
  table.columns.push_back({"status", "", status});
  if (!request.out.empty()) {
    std::ostringstream f;
    write_report_table_csv(f, table, 12);
    write_file_atomically(request.out, f.str());
  }
  run.tables.push_back({"scan", std::move(table)});
  return run;
}

}  // namespace hopper
