// `hopper simulate`: a trajectory of any controller as tidy CSV
// (t_s, y_m, ydot_mps, ta_s, a, force_N, phase), or with --apex-only one row per apex
// (hop, t_s, y_m, period_s, status), streamed without sampling or storing the hops.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper::cli {
namespace {

struct SimulateArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::vector<double> start;  // y, ydot, ta
  long hops = 5;
  double dt = 1e-3;  // output sampling [s] (presentation, not physics)
  double max_stance_time = SimulationOptions{}.max_stance_time;
  std::string out;
  bool apex_only = false;
};

class CsvSink : public TrajectorySink {
 public:
  CsvSink(std::ostream& os, double dt) : os_(os) {
    sample_dt = dt;
    os_ << "t_s,y_m,ydot_mps,ta_s,a,force_N,phase\n";
    os_.precision(10);
  }
  void add(double t, const State& z, Phase phase, double a, double force) override {
    os_ << t << ',' << z.y << ',' << z.ydot << ',' << z.ta << ',' << a << ',' << force << ','
        << to_string(phase) << '\n';
    ++rows;
  }
  long rows = 0;

 private:
  std::ostream& os_;
};

/// One CSV row per hop, formatted into a buffer that is flushed in large blocks.
class ApexRows {
 public:
  explicit ApexRows(std::ostream& os) : os_(os) { os_ << "hop,t_s,y_m,period_s,status\n"; }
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
  const long max_hops = args.apex_only ? 100000000L : 100000L;
  if (args.hops < 1 || args.hops > max_hops)
    throw InputError("--hops must be in [1, " + std::to_string(max_hops) + "]" +
                     (args.apex_only ? "" : " (up to 1e8 with --apex-only)"));
  if (!(args.dt > 0 && args.dt <= 0.1)) throw InputError("--dt must be in (0, 0.1] s");
  if (!(args.max_stance_time > 0)) throw InputError("--max-stance-time must be positive");
  if (!args.start.empty() && args.start.size() != 3) {
    throw InputError("--start expects three numbers: y ydot ta");
  }
  Controller c = resolve_controller(args.system, args.controller);
  State start{c.start_height, 0.0, 0.0};
  if (!args.start.empty()) start = {args.start[0], args.start[1], args.start[2]};
  if (!(start.y > 0)) throw InputError("the start height must be above the ground (y > 0)");

  SimulationOptions opt;
  opt.max_stance_time = args.max_stance_time;
  std::ofstream file;
  const std::string tmp = args.out + ".tmp";
  if (!args.out.empty()) {
    file.open(tmp);
    if (!file) throw InputError("cannot write '" + args.out + "'");
  } else if (global_flags().json) {
    throw InputError("--json needs --out FILE for the trajectory (stdout carries the JSON)");
  }
  std::ostream& os = args.out.empty() ? std::cout : file;
  nlohmann::json summary;
  HopStatus status = HopStatus::apex;
  if (args.apex_only) {
    ApexRows table(os);
    long hop_index = 0;
    const SimulationSummary sum = simulate_hops(
        *c.model, *c.activation, start, args.hops, opt, [&](const Hop& hop, double t_start) {
          table.add(++hop_index, t_start + hop.duration, hop);
          return true;
        });
    table.flush();
    // The report of a sampled run without its list of apex heights (they are the CSV).
    Simulation none;
    none.status = sum.status;
    none.time = sum.time;
    summary = simulation_report(c, start, none, table.rows);
    summary.erase("apex_heights_m");
    summary["hops"] = sum.hops;
    status = sum.status;
  } else {
    CsvSink sink(os, args.dt);
    const Simulation sim =
        simulate(*c.model, *c.activation, start, static_cast<int>(args.hops), opt, &sink);
    summary = simulation_report(c, start, sim, sink.rows);
    status = sim.status;
  }
  if (!args.out.empty()) {
    file.close();
    if (std::rename(tmp.c_str(), args.out.c_str()) != 0)
      throw InputError("cannot write '" + args.out + "'");
  }
  if (!args.out.empty()) summary["out"] = args.out;
  if (global_flags().json) {
    print_json(summary);
  } else {
    spdlog::info("{} hop(s), {} s simulated, ended: {}{}", summary["hops"].get<long>(),
                 summary["time_s"].get<double>(), to_string(status),
                 args.out.empty() ? "" : ", written to " + args.out);
  }
  return status == HopStatus::apex ? 0 : 1;
}

const CommandRegistrar reg(
    "simulate", "simulate a controller and write the trajectory as CSV",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<SimulateArgs>();
      args->system.add_to(sub);
      args->controller.add_to(sub, "start apex height [m] (default: the design/profile orbit)");
      sub.add_option("--start", args->start, "start state instead of an apex: y ydot ta")
          ->expected(3);
      sub.add_option("--hops", args->hops, "number of apex-to-apex hops")->capture_default_str();
      sub.add_option("--dt", args->dt, "sampling interval of the CSV [s]")->capture_default_str();
      sub.add_option("--max-stance-time", args->max_stance_time,
                     "a stance longer than this [s] ends the run as stuck")
          ->capture_default_str();
      sub.add_option("--out", args->out, "CSV file (default: stdout)");
      sub.add_flag("--apex-only", args->apex_only,
                   "one CSV row per apex (hop, t_s, y_m, period_s, status) instead of samples");
      return [args] { return run_simulate(*args); };
    });

}  // namespace
}  // namespace hopper::cli
