// `hopper simulate`: a trajectory of any controller as tidy CSV
// (t_s, y_m, ydot_mps, ta_s, a, force_N, phase).
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <optional>

#include "cli_common.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/model/simulator.hpp"
#include "interrupt.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"

namespace hopper::cli {
namespace {

constexpr double kMaxStartSpeed = 100.0;  ///< |ydot| of a --start state [m/s]
constexpr double kMaxStartTime = 100.0;   ///< |ta| of a --start state [s]

struct SimulateArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::vector<double> start;  // y, ydot, ta
  int hops = 5;
  double dt = 1e-3;  // output sampling [s] (presentation, not physics)
  double max_stance_time = SimulationOptions{}.max_stance_time;
  std::string out;
};

/// At most this many CSV rows (~4 GB): a bound on what one run may write.
constexpr long kMaxRows = 50'000'000;

class CsvSink : public TrajectorySink {
 public:
  CsvSink(std::ostream& os, double dt) : os_(os) {
    sample_dt = dt;
    os_ << "t_s,y_m,ydot_mps,ta_s,a,force_N,phase\n";
    os_.precision(10);
  }
  void add(double t, const State& z, Phase phase, double a, double force) override {
    if (++rows > kMaxRows)
      throw InputError("the trajectory exceeds " + std::to_string(kMaxRows) +
                       " rows (~4 GB): raise --dt or lower --hops");
    if (rows % 4096 == 0 && interrupt_.requested())
      throw Interrupted("simulate interrupted after " + std::to_string(rows) + " rows");
    os_ << t << ',' << z.y << ',' << z.ydot << ',' << z.ta << ',' << a << ',' << force << ','
        << to_string(phase) << '\n';
  }
  long rows = 0;

 private:
  std::ostream& os_;
  Interrupt interrupt_ = interrupt_flag();
};

/// The start state, checked against the system: finite and within the documented box.
State start_state(const SimulateArgs& args, const Controller& c) {
  const double l0 = c.system.parameters.l0;
  if (args.start.empty()) return State{c.start_height, 0.0, 0.0};
  const double y = args.start[0], ydot = args.start[1], ta = args.start[2];
  if (!(y > 0 && y <= l0 + kMaxApexRise))
    throw InputError("--start: y must lie in (0, l0 + " + short_number(kMaxApexRise) + " m] (got " +
                     short_number(y) + ")");
  if (!(std::abs(ydot) <= kMaxStartSpeed))
    throw InputError("--start: ydot must lie in [-" + short_number(kMaxStartSpeed) + ", " +
                     short_number(kMaxStartSpeed) + "] m/s (got " + short_number(ydot) + ")");
  if (!(std::abs(ta) <= kMaxStartTime))
    throw InputError("--start: ta must lie in [-" + short_number(kMaxStartTime) + ", " +
                     short_number(kMaxStartTime) + "] s (got " + short_number(ta) + ")");
  return State{y, ydot, ta};
}

int run_simulate(const SimulateArgs& args) {
  if (global_flags().json && args.out.empty())
    throw InputError("--json needs --out FILE for the trajectory (stdout carries the JSON)");
  check_output_option("--out", args.out);
  Controller c = resolve_controller(args.system, args.controller);
  const State start = start_state(args, c);

  SimulationOptions opt;
  opt.max_stance_time = args.max_stance_time;
  // Refuse up front what would surely exceed the row limit: the first hop's length times
  // the hops (a run whose later hops grow is stopped by the sink at the limit).
  const Hop first = next_apex(*c.model, *c.activation, start, opt);
  const double rows_estimate = first.duration * args.hops / args.dt;
  if (rows_estimate > kMaxRows)
    throw InputError("--hops " + std::to_string(args.hops) + " at --dt " + short_number(args.dt) +
                     " s would write about " + short_number(rows_estimate) + " rows, above " +
                     std::to_string(kMaxRows) + " (~4 GB): raise --dt or lower --hops");

  std::optional<AtomicFile> file;
  if (!args.out.empty()) file.emplace(args.out);
  CsvSink sink(file ? file->stream() : std::cout, args.dt);
  const Simulation sim = simulate(*c.model, *c.activation, start, args.hops, opt, &sink);
  if (file) file->commit();
  nlohmann::json summary = simulation_report(c, start, sim, sink.rows);
  if (!args.out.empty()) summary["out"] = args.out;
  if (global_flags().json) print_json(summary);
  if (sim.status != HopStatus::apex) {
    // Exit 1 with its one line on stderr, also under --json and -q.
    throw ComputationError("the simulation ended: " + to_string(sim.status) + " in hop " +
                           std::to_string(sim.hops.size()) + " at t = " + short_number(sim.time) +
                           " s" + (args.out.empty() ? "" : "; trajectory so far in " + args.out));
  }
  if (!global_flags().json)
    spdlog::info("{} hop(s), {} s simulated, ended: {}{}", sim.hops.size(), short_number(sim.time),
                 to_string(sim.status), args.out.empty() ? "" : ", written to " + args.out);
  return 0;
}

const CommandRegistrar reg(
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
      sub.add_option("--hops", args->hops, "number of apex-to-apex hops")
          ->capture_default_str()
          ->check(integer_in(1, 100000));
      sub.add_option("--dt", args->dt,
                     "sampling interval of the CSV [s]; at most 5e7 rows (~4 GB) are written")
          ->capture_default_str()
          ->check(number_in(1e-6, 0.1));
      sub.add_option("--max-stance-time", args->max_stance_time,
                     "a stance longer than this [s] ends the run as stuck")
          ->capture_default_str()
          ->check(number_in(0, 100, true));
      sub.add_option("--out", args->out, "CSV file (default: stdout)");
      return [args] { return run_simulate(*args); };
    });

}  // namespace
}  // namespace hopper::cli
