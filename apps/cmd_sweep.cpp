// `hopper sweep`: a grid over one or two Table 1 parameters; at every point a controller,
// every fixed point of its return map with all measures (and LIM); tidy CSV + manifest.
// Runs on threads, under mpirun (rank 0 hands out points), or as one shard of a job array.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli_common.hpp"
#include "distribution.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/experiments/sweep_store.hpp"
#include "option_checks.hpp"
#include "progress_bar.hpp"
#include "search_commands.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct SweepArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::vector<std::string> grids;
  std::string controller_kind = "symmetric";
  std::vector<std::string> range;  // "lo:hi" or "lo hi" (range_option)
  int scan_points = 200;
  bool lim = false;
  std::vector<int> lim_dims;
  std::optional<int> lim_iterations;
  unsigned seed = 1;
  GeneticSearchOptions ga;
  std::string out = "sweep.csv";
  std::string shard;
  bool resume = false, yes = false, force = false;
  int threads = 0;
};

SweepOptions build_options(const SweepArgs& a) {
  SweepOptions o;
  for (const auto& g : a.grids)
    o.axes.push_back(with_option("--grid", [&] { return GridAxis::parse(g); }));
  if (o.axes.size() > 2) throw InputError("--grid: at most two grid axes");
  o.base = a.system.base();
  o.overrides = a.system.overrides();
  o.set_controller(a.controller_kind, a.controller.activation_file, a.controller.redesign);
  // Read and checked once here, on every rank (a NaN in a CSV would otherwise make every
  // point `no_controller`).
  with_option("--activation", [&] {
    o.check_profile_file();
    return 0;
  });
  o.y0 = a.controller.y0;
  o.range = range_option(a.range, "--range");
  o.scan_points = a.scan_points;
  o.lim = selected_lim_dimensions(a.lim, a.lim_dims);
  apply_lim_iterations(a.lim_iterations, o.lim_options);
  o.seed = a.seed;
  o.ga = a.ga;
  o.allow_large = a.yes;
  o.check_heights();  // its errors name --y0 or --range
  const std::string e = o.check();
  if (e.empty()) return o;
  if (e.find("confirm to run it") != std::string::npos)
    throw InputError("--grid: " + e.substr(0, e.find("; confirm")) + "; add --yes to run it");
  throw InputError(e);
}

/// The sweep's output paths, before any work and creating nothing: the CSV and the manifest
/// are regular files in an existing writable folder (a device such as /dev/null cannot take
/// the manifest and journal beside it), and the journal is not a FIFO or device.
void check_sweep_outputs(const SweepFiles& files) {
  check_regular_outputs({files.csv, files.manifest, files.journal},
                        "a sweep writes its CSV, manifest and journal as regular files");
}

/// Points one process holds in memory (every finished point until the CSV is written):
/// about kBytesPerPoint each, at most kMaxShardBytes.
constexpr double kBytesPerPoint = 3000;
constexpr double kMaxShardBytes = 4e9;

int run_sweep(const SweepArgs& args) {
  // MPI is initialised first: every rank then checks the options and learns the verdict of
  // all (agree), so a failure on one rank ends every rank at once instead of leaving the
  // others waiting for work.
  auto scheduler = make_scheduler(args.threads);
  const bool root = scheduler->is_root();
  SweepOptions opt;
  Shard shard;
  SweepFiles files;
  std::string fingerprint;
  std::unique_ptr<SweepJournal> journal;
  try {
    agree_before_work(*scheduler, [&] {
      opt = build_options(args);
      if (!args.shard.empty())
        shard = with_option("--shard", [&] { return Shard::parse(args.shard); });
      const double owned_points =
          std::ceil(static_cast<double>(opt.size()) / static_cast<double>(shard.count));
      if (owned_points * kBytesPerPoint > kMaxShardBytes)
        throw InputError("--grid: " + short_number(owned_points) + " points in one process would " +
                         "hold about " + short_number(owned_points * kBytesPerPoint / 1e9) +
                         " GB of results, above the " + short_number(kMaxShardBytes / 1e9) +
                         " GB limit: split the grid with --shard K/N (at most " +
                         short_number(kMaxShardBytes / kBytesPerPoint) + " points per shard)");
      files = SweepFiles::for_csv(args.out);
      fingerprint = opt.fingerprint();
      if (root) {
        check_sweep_outputs(files);
        journal =
            std::make_unique<SweepJournal>(files.journal, opt, shard, args.resume, args.force);
      }
      return fingerprint + " " + shard.to_string();
    });
  } catch (...) {
    if (journal && journal->fresh()) journal->remove();  // another rank failed: leave no journal
    throw;
  }

  std::vector<std::size_t> items;
  std::size_t owned = 0;
  if (root) {
    if (journal->resumed_nothing())
      spdlog::warn("--resume: no journal {} yet, starting the sweep from the beginning",
                   quote_input(files.journal));
    for (std::size_t k : shard_items(opt.size(), shard)) {
      ++owned;
      if (!journal->finished().count(k)) items.push_back(k);
    }
    spdlog::info(
        "sweep {}: {} grid point(s){}, {} to compute on {}{}", fingerprint, opt.size(),
        shard.whole() ? "" : " (shard " + shard.to_string() + ": " + std::to_string(owned) + ")",
        items.size(), scheduler->name(),
        args.resume ? ", " + std::to_string(owned - items.size()) + " resumed" : "");
  }
  ProgressBar bar("sweep", static_cast<int>(items.size()), root && !global_flags().quiet);
  const auto t0 = std::chrono::steady_clock::now();
  scheduler->run(
      items, [&](std::size_t k) { return to_json(compute_sweep_point(opt, k)).dump(); },
      [&](std::size_t k, std::string bytes) {
        const SweepPoint p = sweep_point_from_json(nlohmann::json::parse(bytes));
        journal->append(p);
        bar.step("point " + std::to_string(k) + " " + p.status);
      },
      interrupt_flag());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!root) return 0;
  const auto& done = journal->finished();
  std::size_t present = 0;
  for (std::size_t k : shard_items(opt.size(), shard)) present += done.count(k);
  if (present < owned) {
    if (stop_signal() != 0)
      throw Interrupted("sweep interrupted: " + std::to_string(present) + " of " +
                        std::to_string(owned) + " points done (journal " + files.journal +
                        "); rerun with --resume");
    throw ComputationError("sweep interrupted: " + std::to_string(present) + " of " +
                           std::to_string(owned) + " points done (journal " + files.journal +
                           "); rerun with --resume");
  }
  write_sweep_outputs(files, opt, shard, done,
                      {{"scheduler", scheduler->name()}, {"compute_seconds", seconds}});
  journal->remove();
  std::size_t rows = 0, failures = 0;
  for (const auto& [k, p] : done) {
    if (!shard.owns(k)) continue;
    rows += std::max<std::size_t>(1, p.fixed_points.size());
    failures += p.status != "ok";
  }
  spdlog::info("sweep written to {} ({} rows) and {}", files.csv, rows, files.manifest);
  if (global_flags().json) {
    print_json({{"csv", files.csv},
                {"manifest", files.manifest},
                {"sweep", fingerprint},
                {"shard", shard.to_string()},
                {"points", owned},
                {"rows", rows},
                {"points_without_orbit", failures},
                {"scheduler", scheduler->name()},
                {"compute_seconds", seconds}});
  } else {
    std::printf(
        "sweep of %zu point(s) written to %s (%zu rows, %zu point(s) without orbit or "
        "controller), %.1f s on %s\n",
        owned, files.csv.c_str(), rows, failures, seconds, scheduler->name().c_str());
  }
  return 0;
}

const CommandRegistrar register_sweep(
    "sweep", search_command_description("sweep"), [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<SweepArgs>();
      sub.footer(
          "Runs on threads; under `mpirun -np N hopper sweep ...` rank 0 hands out grid points "
          "to all ranks (output identical for any N). For job arrays: --shard K/N per job, "
          "then `hopper merge`. A killed sweep continues with --resume. See docs/sweeps.md.");
      a->system.add_to(sub);
      sub.add_option("--grid", a->grids,
                     "name=lo:hi:points, e.g. Fmax=1500:3000:31; repeat for a second axis")
          ->required()
          ->take_all();
      sub.add_option("--controller", a->controller_kind,
                     "symmetric (a_S designed at every point) | profile (--activation FILE) | ga "
                     "(a GA baseline regenerated at every point, seed from the point index)")
          ->capture_default_str();
      sub.add_option("--activation", a->controller.activation_file,
                     "one profile for every point. Its signal is frozen: a symmetric profile is "
                     "the a_S designed at its own recorded parameters (see --redesign)");
      sub.add_flag("--redesign", a->controller.redesign,
                   "with a symmetric --activation: rebuild a_S from its kappa and y0 at every "
                   "point instead of freezing the signal");
      sub.add_option("--y0", a->controller.y0,
                     "a_S: fix the design apex height; profile: start of the orbit search [m]; in "
                     "(l0, l0 + 100 m]")
          ->check(number_in(0, 1000, true));
      sub.add_option("--range", a->range,
                     "apex heights [m] searched for fixed points, lo:hi or lo hi, above l0 "
                     "(default l0 .. y* + 0.15)")
          ->expected(1, 2)
          ->type_name("FLOAT")
          ->check(range_values_in(0, 1000, true));
      sub.add_option("--scan-points", a->scan_points, "return-map grid of that search")
          ->capture_default_str()
          ->check(integer_in(2, 100000));
      sub.add_flag("--lim", a->lim, "add LIM1-3 of every stable fixed point (Table 3 settings)");
      sub.add_option("--lim-dim", a->lim_dims, "add one LIM dimension (1, 2 or 3); repeatable")
          ->take_all()
          ->check(integer_in(1, 3));
      sub.add_option("--lim-iterations", a->lim_iterations,
                     "trajectories per LIM (default Table 3: 500 / 1000 / 1000)")
          ->check(integer_in(1, kLimMaxIterations));
      sub.add_option("--seed", a->seed, "master seed; GA and LIM seeds derive from (seed, point)")
          ->capture_default_str()
          ->check(seed_range());
      sub.add_option("--ga-population", a->ga.population, "--controller ga: individuals per island")
          ->capture_default_str()
          ->check(integer_in(4, kGaMaxPopulation));
      sub.add_option("--ga-generations", a->ga.generations, "--controller ga: generations")
          ->capture_default_str()
          ->check(integer_in(1, kGaMaxGenerations));
      sub.add_option("--ga-islands", a->ga.islands, "--controller ga: islands")
          ->capture_default_str()
          ->check(integer_in(1, kGaMaxIslands));
      sub.add_option("--ga-nodes", a->ga.family.nodes, "--controller ga: profile nodes")
          ->capture_default_str()
          ->check(integer_in(2, static_cast<long long>(kMaxNodes)));
      sub.add_option("--ga-nlopt-evals", a->ga.nlopt_max_evaluations,
                     "--controller ga: NLopt refinement budget per island")
          ->capture_default_str()
          ->check(integer_in(0, kGaMaxNloptEvaluations));
      sub.add_option("--out", a->out,
                     "CSV file; the manifest is written beside it (.json), the journal "
                     "(.journal) while it runs")
          ->capture_default_str();
      sub.add_option("--shard", a->shard, "compute only points k with k % N == K (K in 0..N-1)");
      sub.add_flag("--resume", a->resume,
                   "reuse the finished points of a killed run (its journal); without a journal "
                   "the sweep starts from the beginning");
      sub.add_flag("--force", a->force,
                   "start over even if a journal of an earlier run exists (it is replaced)");
      sub.add_flag("--yes", a->yes, "run grids of more than 1e6 points");
      sub.add_option("--threads", a->threads,
                     "worker threads without MPI (0: one per available CPU: the affinity mask, "
                     "SLURM_CPUS_PER_TASK or OMP_NUM_THREADS)")
          ->capture_default_str()
          ->check(integer_in(0, kMaxThreads));
      return [a] { return run_sweep(*a); };
    });

}  // namespace
}  // namespace hopper::cli
