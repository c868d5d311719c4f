#include "hopper/experiments/sweep_request.hpp"

#include <algorithm>
#include <cmath>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/common/quantities.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/experiments/profile_builders.hpp"
#include "hopper/experiments/sweep_store.hpp"

namespace hopper {

const FieldTable<SweepRequest>& SweepRequest::fields() {
  using R = SweepRequest;
  using T = FieldType;
  static const FieldTable<R> table = {
      {"grid", "--grid", T::texts, &R::grid,
       "one or two grid axes name=lo:hi:points, e.g. Fmax=1500:3000:31 (Python also a dict "
       "{\"Fmax\": (1500, 3000, 31)})"},
      {"controller", "--controller", T::text, &R::controller,
       "the controller at every point (a_S designed there, the profile file, or a GA baseline "
       "regenerated there, seed from the point index)",
       "", NAN, NAN, false, 0, "symmetric|profile|ga"},
      {"profile", "--activation", T::text, &R::profile,
       "one profile file (JSON or CSV t_s,a) for every point; its signal is frozen (a "
       "symmetric profile is the a_S designed at its own recorded parameters) unless redesign"},
      {"redesign", "--redesign", T::flag, &R::redesign,
       "with a symmetric profile: rebuild a_S from its kappa and y0 at every point instead of "
       "freezing the signal"},
      {"y0", "--y0", T::optional_real, &R::y0,
       "a_S: fix the design apex height; profile: start of the orbit search; in (l0, l0 + 100 m]",
       "m", 0, 1000, true},
      {"range", "--range", T::range, &R::range,
       "apex heights searched for fixed points, above l0 (default l0 .. y* + 0.15)", "m", 0, 1000,
       true},
      {"scan_points", "--scan-points", T::integer, &R::scan_points,
       "return-map grid of that search", "", 2, 100000},
      {"lim", "--lim", T::dimensions, &R::lim,
       "LIM dimensions of every stable fixed point (Table 3 settings)", "", 1, 3},
      {"lim_iterations", "--lim-iterations", T::optional_integer, &R::lim_iterations,
       "trajectories per LIM (default Table 3: 500 / 1000 / 1000)", "", 1, kLimMaxIterations},
      {"seed", "--seed", T::integer, &R::seed,
       "master seed; GA and LIM seeds derive from (seed, point)", "", 0,
       static_cast<double>(kMaxSeed)},
      {"threads", "--threads", T::integer, &R::threads,
       "worker threads without MPI (0: one per available CPU: the affinity mask, "
       "SLURM_CPUS_PER_TASK or OMP_NUM_THREADS); the numbers do not depend on it",
       "", 0, kMaxThreads},
      {"allow_large", "--yes", T::flag, &R::allow_large, "run grids of more than 1e6 points"},
      {"ga_population", "--ga-population", T::integer, &R::ga_population,
       "controller ga: individuals per island", "", 4, kGaMaxPopulation},
      {"ga_generations", "--ga-generations", T::integer, &R::ga_generations,
       "controller ga: generations", "", 1, kGaMaxGenerations},
      {"ga_islands", "--ga-islands", T::integer, &R::ga_islands, "controller ga: islands", "", 1,
       kGaMaxIslands},
      {"ga_nodes", "--ga-nodes", T::integer, &R::ga_nodes, "controller ga: profile nodes", "", 2,
       static_cast<double>(kMaxNodes)},
      {"ga_nlopt_evals", "--ga-nlopt-evals", T::integer, &R::ga_nlopt_evals,
       "controller ga: NLopt refinement budget per island", "", 0, kGaMaxNloptEvaluations},
  };
  return table;
}

const CommandDoc& SweepRequest::doc() {
  static const CommandDoc d{
      "sweep", "grid over one or two parameters: fixed points, measures and LIM per point",
      "A grid over one or two Table 1 parameters; at every grid point a controller and every\n"
      "fixed point of its apex return map with all measures (docs/sweeps.md). The CLI runs on\n"
      "threads, under `mpirun -np N hopper sweep ...` (rank 0 hands out grid points; output\n"
      "identical for any N) or as one shard of a job array (--shard K/N, then `hopper merge`),\n"
      "and writes a tidy CSV and its manifest (a killed sweep continues with --resume); Python\n"
      "runs the points on threads in this process and writes nothing.\n",
      "a dict: sweep (the fingerprint the CLI's manifest records), points, rows,\n"
      "points_without_orbit, options (the manifest's configuration), columns (the CSV's header,\n"
      "in order), units (each column's unit as the CSV's \"# units:\" line gives it: \"m\", "
      "\"Hz\",\n"
      "\"1\" dimensionless, \"-\" text, flag or count) and \"table\": NumPy arrays, in that "
      "order,\n"
      "over the rows of the CLI's CSV (one per fixed point; a point without one has one row with\n"
      "fixed_point -1 and NaN measures): point, the axes' parameter values, fixed_point, y_star\n"
      "[m], stable, every measure column (y_max [m], frequency [Hz], period [s], floquet, C_EL,\n"
      "W_CE [J], P_H, P_W, kappa and y0 for a_S, LIMd, LIMd_verified) and status.\n"
      "hopper.to_xarray turns the result into an xarray.Dataset over the grid. The GIL is\n"
      "released; Ctrl-C stops the call (KeyboardInterrupt) after the points in progress.\n"};
  return d;
}

namespace {

/// The options of `r` on `base` with `overrides`; `system_given` false: a profile file must
/// record the system it runs on.
SweepOptions sweep_options(const SweepRequest& r, const SystemSpec& base,
                           const SystemOverrides& overrides, bool system_given) {
  check_fields(r, SweepRequest::fields());
  SweepOptions o;
  for (const std::string& g : r.grid)
    o.axes.push_back(with_field("grid", [&] { return GridAxis::parse(g); }));
  if (o.axes.empty() || o.axes.size() > 2)
    throw InputError("grid", "a sweep needs one or two grid axes (name=lo:hi:points)");
  o.base = base;
  o.overrides = overrides;
  o.set_controller(r.controller, r.profile, r.redesign);
  if (!system_given && !r.profile.empty() && !profile_file_records_system(r.profile))
    throw InputError("profile",
                     quote_input(r.profile) + " records no system: give the system it runs on");
  o.y0 = r.y0;
  o.range = r.range;
  o.scan_points = r.scan_points;
  o.lim = r.lim;
  o.lim_options.iterations = r.lim_iterations;
  o.seed = static_cast<unsigned>(r.seed);
  o.ga.population = r.ga_population;
  o.ga.generations = r.ga_generations;
  o.ga.islands = r.ga_islands;
  o.ga.family.nodes = r.ga_nodes;
  o.ga.nlopt_max_evaluations = r.ga_nlopt_evals;
  o.allow_large = r.allow_large;
  o.check_heights();  // first: its errors name y0 or range
  const std::string e = o.check();
  if (e.find("confirm to run it") != std::string::npos)
    throw InputError("allow_large", e.substr(0, e.find("; confirm")) + ": set it to run them");
  if (!e.empty()) throw InputError(e);
  // Read once here (a NaN in a CSV would otherwise make every point `no_controller`).
  with_field("profile", [&] { o.check_profile_file(); });
  return o;
}

}  // namespace

SweepOptions SweepRequest::options(const SystemSpec& base, const SystemOverrides& overrides) const {
  return sweep_options(*this, base, overrides, true);
}

SweepOptions SweepRequest::options(const std::optional<SystemSpec>& system) const {
  if (!system) return sweep_options(*this, SystemSpec{}, {}, false);
  // As the CLI's --fl, --fv and --param give it (so the fingerprint is the CLI's): the
  // changed values, or with a profile file every value (the whole system replaces the
  // file's), the swept parameters excepted.
  SystemSpec base = *system;
  base.parameters = Parameters{};
  SystemOverrides overrides;
  overrides.fl = system->fl;
  overrides.fv = system->fv;
  const bool every_value = !profile.empty() || controller == "profile";
  for (const auto& name : Parameters::names()) {
    const bool swept = std::any_of(grid.begin(), grid.end(), [&](const std::string& g) {
      return g.compare(0, g.find('='), name) == 0 && g.find('=') == name.size();
    });
    const double v = system->parameters.get(name);
    if (!swept && (every_value || v != Parameters{}.get(name)))
      overrides.parameters.emplace_back(name, v);
  }
  return sweep_options(*this, base, overrides, true);
}

void check_points_in_memory(const SweepOptions& o, int shards) {
  constexpr double kBytesPerPoint = 3000, kMaxBytes = 4e9;
  const double points =
      std::ceil(static_cast<double>(o.size()) / static_cast<double>(std::max(shards, 1)));
  if (points * kBytesPerPoint > kMaxBytes)
    throw InputError("grid", short_number(points) + " points in one process would hold about " +
                                 short_number(points * kBytesPerPoint / 1e9) +
                                 " GB of results, above the " + short_number(kMaxBytes / 1e9) +
                                 " GB limit: split the grid with --shard K/N (at most " +
                                 short_number(kMaxBytes / kBytesPerPoint) + " points per shard)");
}

void run_sweep_points(const SweepOptions& o, const std::vector<std::size_t>& items,
                      Scheduler& scheduler, const std::function<void(const SweepPoint&)>& done,
                      const Interrupt& interrupt) {
  scheduler.run(
      items, [&](std::size_t k) { return to_json(compute_sweep_point(o, k)).dump(); },
      [&](std::size_t, std::string bytes) {
        done(sweep_point_from_json(nlohmann::json::parse(bytes)));
      },
      interrupt);
}

namespace {

/// The rows of every point as one table in the CSV's columns (sweep_csv_columns).
ReportTable sweep_table(const SweepOptions& o, const std::map<std::size_t, SweepPoint>& points) {
  std::vector<SweepRow> rows;
  for (const auto& [k, p] : points)
    for (SweepRow& r : sweep_rows(p)) rows.push_back(std::move(r));
  const std::size_t n = rows.size();
  ReportTable t{{n}, {}};
  for (const std::string& c : sweep_csv_columns(o)) {
    const std::string unit = quantity_unit(c).value_or("");
    if (c == "point" || c == "fixed_point") {
      std::vector<long long> v(n);
      for (std::size_t i = 0; i < n; ++i)
        v[i] = c == "point" ? static_cast<long long>(rows[i].point) : rows[i].fixed_point;
      t.columns.push_back({c, unit, v});
    } else if (c == "stable") {
      std::vector<bool> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = rows[i].fixed_point >= 0 && rows[i].stable;
      t.columns.push_back({c, unit, v});
    } else if (c == "status") {
      std::vector<std::string> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = rows[i].status;
      t.columns.push_back({c, unit, v});
    } else {
      const auto axis = std::find_if(o.axes.begin(), o.axes.end(),
                                     [&](const GridAxis& a) { return a.name == c; });
      std::vector<double> v(n, NAN);
      for (std::size_t i = 0; i < n; ++i) {
        const SweepRow& r = rows[i];
        if (axis != o.axes.end())
          v[i] = r.values[static_cast<std::size_t>(axis - o.axes.begin())];
        else if (c == "y_star")
          v[i] = r.fixed_point >= 0 ? r.y_star : NAN;
        else if (const auto it = r.columns.find(c); it != r.columns.end())
          v[i] = it->second;
      }
      t.columns.push_back({c, unit, v});
    }
  }
  return t;
}

}  // namespace

SweepRun run_sweep(const SweepOptions& o, Scheduler& scheduler, const SweepHooks& hooks) {
  check_points_in_memory(o);
  std::vector<std::size_t> items(o.size());
  for (std::size_t k = 0; k < items.size(); ++k) items[k] = k;
  SweepRun run;
  run_sweep_points(
      o, items, scheduler,
      [&](const SweepPoint& p) {
        run.points[p.index] = p;
        if (hooks.progress) hooks.progress(run.points.size(), items.size());
      },
      hooks.interrupt);
  run.complete = run.points.size() == o.size();
  if (!run.complete) return run;
  const ReportTable table = sweep_table(o, run.points);
  std::size_t without_orbit = 0;
  for (const auto& [k, p] : run.points) without_orbit += p.status != "ok";
  nlohmann::json units = nlohmann::json::object();
  for (const std::string& c : sweep_csv_columns(o)) units[c] = quantity_unit(c).value_or("-");
  run.report = {{"sweep", o.fingerprint()},
                {"points", o.size()},
                {"rows", table.shape[0]},
                {"points_without_orbit", without_orbit},
                {"options", o.to_json()},
                {"columns", sweep_csv_columns(o)},
                {"units", units}};
  run.tables = {{"rows", table}};
  return run;
}

}  // namespace hopper
