// `hopper sweep`: a grid over one or two Table 1 parameters; at every point a controller,
// every fixed point of its return map with all measures (and LIM); tidy CSV + manifest.
// Runs on threads, under mpirun (rank 0 hands out points), or as one shard of a job array.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "cli_common.hpp"
#include "distribution.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/sweep_request.hpp"
#include "hopper/experiments/sweep_store.hpp"
#include "progress_bar.hpp"
#include "request_options.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct SweepArgs {
  SystemOptions system;
  RequestOptions<SweepRequest> sweep;
  // The CLI's files (Python holds the points in memory instead).
  std::string out = "sweep.csv";
  std::string shard;
  bool resume = false, force = false;
};

/// The sweep's output paths, before any work and creating nothing: the CSV and the manifest
/// are regular files in an existing writable folder (a device such as /dev/null cannot take
/// the manifest and journal beside it), and the journal is not a FIFO or device.
void check_sweep_outputs(const SweepFiles& files) {
  check_regular_outputs({files.csv, files.manifest, files.journal},
                        "a sweep writes its CSV, manifest and journal as regular files");
}

int run_sweep_command(const SweepArgs& args) {
  const SweepRequest request = args.sweep.request();
  // MPI is initialised first: every rank then checks the options and learns the verdict of
  // all (agree), so a failure on one rank ends every rank at once instead of leaving the
  // others waiting for work.
  auto scheduler = make_scheduler(request.threads);
  const bool root = scheduler->is_root();
  SweepOptions opt;
  Shard shard;
  SweepFiles files;
  std::string fingerprint;
  std::unique_ptr<SweepJournal> journal;
  try {
    agree_before_work(*scheduler, [&] {
      opt = args.sweep.spelled(
          [&] { return request.options(args.system.base(), args.system.overrides()); });
      if (!args.shard.empty())
        shard = with_option("--shard", [&] { return Shard::parse(args.shard); });
      args.sweep.spelled([&] { check_points_in_memory(opt, shard.count); });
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
  run_sweep_points(
      opt, items, *scheduler,
      [&](const SweepPoint& p) {
        journal->append(p);
        bar.step("point " + std::to_string(p.index) + " " + p.status);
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

const CommandRegistrar register_sweep(SweepRequest::doc(), [](CLI::App& sub) -> Runner {
  auto a = std::make_shared<SweepArgs>();
  a->system.add_to(sub);
  a->sweep.add_to(sub, SweepRequest::fields());
  sub.add_option("--out", a->out,
                 "CSV file; the manifest is written beside it (.json), the journal (.journal) "
                 "while it runs")
      ->capture_default_str();
  sub.add_option("--shard", a->shard, "compute only points k with k % N == K (K in 0..N-1)");
  sub.add_flag("--resume", a->resume,
               "reuse the finished points of a killed run (its journal); without a journal the "
               "sweep starts from the beginning");
  sub.add_flag("--force", a->force,
               "start over even if a journal of an earlier run exists (it is replaced)");
  return [a] { return run_sweep_command(*a); };
});

}  // namespace
}  // namespace hopper::cli
