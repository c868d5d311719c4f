// `hopper simulate`: a trajectory of any controller as tidy CSV
// (t, y, ydot, ta, a, force, phase), or with --apex-only one row per apex
// (hop, t, y, period, status), streamed without sampling or storing the hops.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <iterator>
#include <optional>

#include "cli_common.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/simulate_request.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct SimulateArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::vector<double> start;  // y, ydot, ta
  long hops = SimulateRequest{}.hops;
  double dt = SimulateRequest{}.dt;  // output sampling [s] (presentation, not physics)
  double max_stance_time = SimulateRequest{}.max_stance_time;
  std::string out;
  bool apex_only = false;
};

/// At most this many CSV rows (~4 GB): a bound on what one run may write.
constexpr long kMaxRows = 50'000'000;
/// --apex-only streams the hops (up to kMaxApexHops); sampled runs keep every hop in memory.
constexpr long kMaxApexHops = ranges::kMaxApexHops;

class CsvSink : public TrajectorySink {
 public:
  CsvSink(std::ostream& os, double dt) : csv_(os, {"t", "y", "ydot", "ta", "a", "force", "phase"}) {
    sample_dt = dt;
  }
  void add(double t, const State& z, Phase phase, double a, double force) override {
    if (++rows > kMaxRows)
      throw InputError("the trajectory exceeds " + std::to_string(kMaxRows) +
                       " rows (~4 GB): raise --dt or lower --hops");
    if (rows % 4096 == 0 && interrupt_.requested())
      throw Interrupted("simulate interrupted after " + std::to_string(rows) + " rows");
    csv_.number(t).number(z.y).number(z.ydot).number(z.ta).number(a).number(force);
    csv_.text(to_string(phase)).end_row();
  }
  long rows = 0;

 private:
  CsvWriter csv_;
  Interrupt interrupt_ = interrupt_flag();
};

/// One CSV row per hop, formatted into a buffer that is flushed in large blocks (up to 1e8
/// rows: fmt, not CsvWriter; every field is a number or a status word, never quoted).
class ApexRows {
 public:
  explicit ApexRows(std::ostream& os) : os_(os) {
    os_ << csv_preamble(std::vector<std::string>{"hop", "t", "y", "period", "status"});
  }
  ~ApexRows() { flush(); }
  void add(long hop, double t_end, const Hop& h) {
    fmt::format_to(std::back_inserter(buf_), "{},{:.10g},{:.10g},{:.10g},{}\n", hop, t_end, h.end.y,
                   h.duration, to_string(h.status));
    ++rows;
    if (buf_.size() > (1 << 16)) flush();
  }
  void flush() {
    os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }
  long rows = 0;

 private:
  std::ostream& os_;
  fmt::memory_buffer buf_;
};

int run_simulate(const SimulateArgs& args) {
  if (global_flags().json && args.out.empty())
    throw InputError("--json needs --out FILE for the trajectory (stdout carries the JSON)");
  check_output_option("--out", args.out);
  SimulateRequest request;
  if (!args.start.empty()) request.start = {args.start[0], args.start[1], args.start[2]};
  request.hops = args.hops;
  request.dt = args.dt;
  request.max_stance_time = args.max_stance_time;
  request.apex_only = args.apex_only;
  request.check();
  Controller c = resolve_controller(args.system, args.controller);
  const State start = request.start_state(c);
  const SimulationOptions opt = request.options();
  std::optional<AtomicFile> file;
  if (!args.out.empty()) file.emplace(args.out);
  std::ostream& os = file ? file->stream() : std::cout;
  nlohmann::json summary;
  HopStatus status = HopStatus::apex;
  long hops_done = 0;
  double time_done = 0;
  if (args.apex_only) {
    ApexRows table(os);
    long hop_index = 0;
    const Interrupt interrupt = interrupt_flag();
    const SimulationSummary sum = simulate_hops(
        *c.model, *c.activation, start, args.hops, opt, [&](const Hop& hop, double t_start) {
          table.add(++hop_index, t_start + hop.duration, hop);
          if (hop_index % 4096 == 0 && interrupt.requested())
            throw Interrupted("simulate interrupted after " + std::to_string(hop_index) + " hops");
          return true;
        });
    table.flush();
    // The report of a sampled run without its list of apex heights (they are the CSV).
    Simulation none;
    none.status = sum.status;
    none.time = sum.time;
    summary = simulation_report(c, start, none, table.rows);
    summary.erase("apex_heights");
    summary["hops"] = sum.hops;
    status = sum.status;
    hops_done = sum.hops;
    time_done = sum.time;
  } else {
    request.check_samples(c, start, kMaxRows);  // a CSV of at most kMaxRows rows (~4 GB)
    CsvSink sink(os, args.dt);
    const Simulation sim =
        simulate(*c.model, *c.activation, start, static_cast<int>(args.hops), opt, &sink);
    summary = simulation_report(c, start, sim, sink.rows);
    status = sim.status;
    hops_done = static_cast<long>(sim.hops.size());
    time_done = sim.time;
  }
  if (file) file->commit();
  if (!args.out.empty()) summary["out"] = args.out;
  if (global_flags().json) print_json(summary);
  if (status != HopStatus::apex) {
    // Exit 1 with its one line on stderr, also under --json and -q.
    throw ComputationError("the simulation ended: " + to_string(status) + " in hop " +
                           std::to_string(hops_done) + " at t = " + short_number(time_done) + " s" +
                           (args.out.empty() ? "" : "; trajectory so far in " + args.out));
  }
  if (!global_flags().json)
    spdlog::info("{} hop(s), {} s simulated, ended: {}{}", hops_done, short_number(time_done),
                 to_string(status), args.out.empty() ? "" : ", written to " + args.out);
  return 0;
}

const CommandRegistrar register_simulate(
    "simulate", "simulate a controller and write the trajectory as CSV",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<SimulateArgs>();
      args->system.add_to(sub);
      args->controller.add_to(sub, "start apex height [m] (default: the design/profile orbit)");
      sub.add_option("--start", args->start,
                     "start state instead of an apex: y ydot ta (y in (0, l0 + 100] m, |ydot| "
                     "<= 100 m/s, |ta| <= 100 s)")
          ->expected(3)
          ->check(number_in(-1e3, 1e3));
      sub.add_option("--hops", args->hops,
                     "number of apex-to-apex hops (at most 1e5 sampled, 1e8 with --apex-only)")
          ->capture_default_str()
          ->check(integer_in(1, kMaxApexHops));
      sub.add_option("--dt", args->dt,
                     "sampling interval of the CSV [s]; at most 5e7 rows (~4 GB) are written")
          ->capture_default_str()
          ->check(number_in(ranges::kMinDt, ranges::kMaxDt));
      sub.add_option("--max-stance-time", args->max_stance_time,
                     "a stance longer than this [s] ends the run as stuck")
          ->capture_default_str()
          ->check(number_in(0, ranges::kMaxStanceTime, true));
      sub.add_option("--out", args->out, "CSV file (default: stdout)");
      sub.add_flag("--apex-only", args->apex_only,
                   "one CSV row per apex (hop, t, y, period, status) instead of samples");
      return [args] { return run_simulate(*args); };
    });

}  // namespace
}  // namespace hopper::cli
