#include "hopper/experiments/basin_request.hpp"

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

const FieldTable<BasinRequest>& BasinRequest::fields() {
  using R = BasinRequest;
  using T = FieldType;
  static const FieldTable<R> table = {
      {"plane", "--plane", T::text, &R::plane, "y (1-D, on the section) | y-ta | y-ydot"},
      {"grid", "--grid", T::grid, &R::grid,
       "points NxM along y x the second axis, each >= 2, at most 5e7 in all; N for plane y"},
      {"y_range", "--y-range", T::range, &R::y_range,
       "heights, default the Table 3 box (l0 .. 3 on plane y, else 0 .. 3)", "m",
       -ranges::kMaxBasinRange, ranges::kMaxBasinRange},
      {"v_range", "--v-range", T::range, &R::v_range,
       "second axis, t_a [s] or ydot [m/s], default the Table 3 box (t_a -2.01 .. 2.01, "
       "ydot -1.1 .. 1)",
       "", -ranges::kMaxBasinRange, ranges::kMaxBasinRange},
      {"hops", "--hops", T::integer, &R::hops, "hops per trajectory before it counts as diverging",
       "", 1, 100000},
      {"threads", "--threads", T::integer, &R::threads,
       "worker threads (0: all cores; the result does not depend on it)", "", 0, 1024},
      {"wide_lanes", "--wide-lanes", T::flag, &R::wide_lanes,
       "four returns per AVX2 operation (FMA, glibc's vector exp): faster, within rounding of "
       "the default's odeint bits; the result's \"lanes\" says which ran"},
      {"out", "--out", T::text, &R::out,
       "write the grid as tidy CSV (y, ta, ydot, converged, hops, fate)"},
  };
  return table;
}

const CommandDoc& BasinRequest::doc() {
  static const CommandDoc d{
      "basin", "brute-force basin of attraction on a grid and its radius",
      "Brute-force basin of attraction of the stable periodic orbit on a grid of starts, and the\n"
      "radius of the largest converging circle around the fixed point (Table 3 weights): the\n"
      "truth the LIM is checked against (docs/lim.md). A feedback controller file\n"
      "(docs/controllers.md) starts every point with the orbit's apex activation a* and\n"
      "converges on (y, a); its report adds kind, feedback, a_star, multipliers and\n"
      "abs_floquet.\n",
      "a dict with the report's keys (plane, grid, y_star [m], radius, radius_limited_by_grid,\n"
      "converging_points, points, apex_returns, lanes, neighbourhood [m], threads,\n"
      "closest_nonconverging, interval for plane y, out when written) and NumPy arrays: axes\n"
      "y [m] (nx) and ta [s] or ydot [m/s] (ny); converged (ny, nx) bool, hops (ny, nx) int,\n"
      "fate (ny, nx) str, where [j, i] is the start (y[i], second axis[j]) (plane y: ny = 1,\n"
      "ta = [0]): the points of the CSV that out= writes. The GIL is released; Ctrl-C stops\n"
      "the call once the library polls it.\n"};
  return d;
}

std::pair<int, int> parse_basin_grid(const std::string& s, bool one_d) {
  auto malformed = [&] {
    return InputError("grid", "malformed grid " + quote_input(s) + " (expected " +
                                  (one_d ? "e.g. 701 or 701x1" : "NxM, e.g. 201x201") + ")");
  };
  auto number = [&](const std::string& t) {
    if (t.empty() || t.size() > 7 || t.find_first_not_of("0123456789") != std::string::npos)
      throw malformed();
    return std::stoi(t);
  };
  const auto x = s.find('x');
  if (x == std::string::npos) {
    if (!one_d) throw malformed();
    return {number(s), 1};
  }
  return {number(s.substr(0, x)), number(s.substr(x + 1))};
}

BasinOptions BasinRequest::options() const {
  check_fields(*this, fields());
  BasinOptions o;
  o.plane = with_field("plane", [&] { return parse_basin_plane(plane); });
  const bool one_d = o.plane == BasinPlane::y;
  const auto [nx, ny] = parse_basin_grid(grid, one_d);
  if (one_d && ny != 1)
    throw InputError("grid",
                     "plane y takes a 1-D grid (e.g. 701 or 701x1), not " + quote_input(grid));
  if (nx < 2 || (!one_d && ny < 2) || static_cast<long long>(nx) * ny > kBasinMaxPoints)
    throw InputError("grid", quote_input(grid) +
                                 " needs at least 2 points per axis and at most 5e7 points in all");
  o.nx = nx;
  o.ny = one_d ? 1 : ny;
  if (y_range) {
    if (!(y_range->first >= 0)) throw InputError("y_range", "the heights need 0 <= lo < hi [m]");
    o.y_lo = y_range->first;
    o.y_hi = y_range->second;
  }
  if (v_range) {
    if (one_d) throw InputError("v_range", "a second axis needs a 2-D plane (y-ta or y-ydot)");
    o.v_range = v_range;
  }
  o.max_hops = hops;
  o.threads = threads;
  o.simulation.wide_lanes = wide_lanes;
  if (!out.empty()) with_field("out", [&] { check_output_path(out); });
  o.validate();
  return o;
}

namespace {

/// The axes and the grid of `r` as the report's tables.
std::vector<std::pair<std::string, ReportTable>> basin_tables(const BasinResult& r) {
  const auto nx = static_cast<std::size_t>(r.nx), ny = static_cast<std::size_t>(r.ny);
  std::vector<double> y(nx), second(ny);
  std::vector<bool> converging(r.points.size());
  std::vector<long long> hop_count(r.points.size());
  std::vector<std::string> fate(r.points.size());
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const BasinPoint& p = r.points[k];
    const std::size_t i = k % nx, j = k / nx;
    if (j == 0) y[i] = p.y;
    if (i == 0) second[j] = r.plane == BasinPlane::y_ydot ? p.ydot : p.ta;
    converging[k] = converged(p.fate);
    hop_count[k] = p.hops;
    fate[k] = to_string(p.fate);
  }
  const bool ydot = r.plane == BasinPlane::y_ydot;
  return {
      {"y", {{nx}, {{"y", "m", y}}}},
      {"second", {{ny}, {{ydot ? "ydot" : "ta", ydot ? "m/s" : "s", second}}}},
      {"grid",
       {{ny, nx}, {{"converged", "", converging}, {"hops", "", hop_count}, {"fate", "", fate}}}}};
}

}  // namespace

void finish_basin_run(BasinRun& run, const BasinRequest& request) {
  if (!request.out.empty()) {
    run.result.write_csv(request.out);
    run.report["out"] = request.out;
  }
  run.tables = basin_tables(run.result);
}

BasinRun run_basin(const Controller& c, const FixedPoint& orbit, const BasinRequest& request,
                   const BasinHooks& hooks) {
  BasinOptions opt = request.options();
  opt.interrupt = hooks.interrupt;
  opt.progress = hooks.progress;
  opt.map_points = hooks.map_points;
  BasinRun run;
  run.orbit = orbit;
  run.result = compute_basin(*c.model, *c.activation, orbit.y, opt);
  if (!run.result.ok()) return run;
  run.report = basin_report(c, run.result);
  finish_basin_run(run, request);
  return run;
}

}  // namespace hopper
