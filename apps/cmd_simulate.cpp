// `hopper simulate`: a trajectory of any controller as tidy CSV
// (t, y, ydot, ta, a, force, phase), or with --apex-only one row per apex
// (hop, t, y, period, status), streamed without sampling or storing the hops.
#include <spdlog/spdlog.h>

#include <iostream>
#include <optional>

#include "cli_common.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/simulate_request.hpp"
#include "hopper/experiments/trajectory_csv.hpp"
#include "request_options.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct SimulateArgs {
  SystemOptions system;
  ControllerOptions controller;
  RequestOptions<SimulateRequest> simulate;
};

int run_simulate_command(const SimulateArgs& args) {
  const SimulateRequest request = args.simulate.request();
  if (global_flags().json && request.out.empty())
    throw InputError("--json needs --out FILE for the trajectory (stdout carries the JSON)");
  request.check();  // before the controller's design
  Controller c = resolve_controller(args.system, args.controller);
  std::optional<AtomicFile> file;
  if (!request.out.empty()) file.emplace(request.out);
  const SimulateRun run =
      simulate_to_csv(c, request, file ? file->stream() : std::cout, interrupt_flag());
  if (file) file->commit();
  nlohmann::json summary = run.report;
  if (!request.out.empty()) summary["out"] = request.out;
  if (global_flags().json) print_json(summary);
  if (run.status != HopStatus::apex) {
    // Exit 1 with its one line on stderr, also under --json and -q.
    throw ComputationError(run.ended() +
                           (request.out.empty() ? "" : "; trajectory so far in " + request.out));
  }
  if (!global_flags().json)
    spdlog::info("{} hop(s), {} s simulated, ended: {}{}", run.hops, short_number(run.time),
                 to_string(run.status), request.out.empty() ? "" : ", written to " + request.out);
  return 0;
}

const CommandRegistrar register_simulate(SimulateRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<SimulateArgs>();
  args->system.add_to(sub);
  args->controller.add_to(sub, "start apex height [m] (default: the design/profile orbit)");
  args->simulate.add_to(sub, SimulateRequest::fields());
  return [args] { return run_simulate_command(*args); };
});

}  // namespace
}  // namespace hopper::cli
