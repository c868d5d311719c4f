// `hopper simulate`: a trajectory of any controller as tidy CSV
// (t_s, y_m, ydot_mps, ta_s, a, force_N, phase).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper::cli {
namespace {

struct SimulateArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::vector<double> start;  // y, ydot, ta
  int hops = 5;
  double dt = 1e-3;  // output sampling [s] (presentation, not physics)
  double max_stance_time = SimulationOptions{}.max_stance_time;
  std::string out;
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

int run_simulate(const SimulateArgs& args) {
  if (args.hops < 1 || args.hops > 100000) throw InputError("--hops must be in [1, 100000]");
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
  CsvSink sink(args.out.empty() ? std::cout : file, args.dt);
  const Simulation sim = simulate(*c.model, *c.activation, start, args.hops, opt, &sink);
  if (!args.out.empty()) {
    file.close();
    if (std::rename(tmp.c_str(), args.out.c_str()) != 0)
      throw InputError("cannot write '" + args.out + "'");
  }
  nlohmann::json summary = simulation_report(c, start, sim, sink.rows);
  if (!args.out.empty()) summary["out"] = args.out;
  if (global_flags().json) {
    print_json(summary);
  } else {
    spdlog::info("{} hop(s), {} s simulated, ended: {}{}", sim.hops.size(), sim.time,
                 to_string(sim.status), args.out.empty() ? "" : ", written to " + args.out);
  }
  return sim.status == HopStatus::apex ? 0 : 1;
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
      return [args] { return run_simulate(*args); };
    });

}  // namespace
}  // namespace hopper::cli
