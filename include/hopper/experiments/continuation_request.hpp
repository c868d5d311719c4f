#pragma once
// What `hopper continue` and Python's hopper.continuation ask for, written once
// (ContinuationRequest::fields: the table both front ends build their options from), and the
// one place that decides what those values mean: the default parameter range (0.5 to 1.5
// times the base value), that the base value lies inside it, that the start heights lie in
// flight, the LIM budget, the step limits. Both front ends resolve the controller with a
// ControllerRequest (the frozen reading: a continuation never redesigns), build a
// ContinuationRequest and print or convert its report and tables, so the same input gives
// the same answer (and the same error) from either. The report's JSON is the CLI's --json.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/common/interrupt.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/continuation.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper {

struct ContinuationRequest {
  std::string vary = ContinuationOptions{}.parameter;  ///< the Table 1 parameter continued
  std::optional<double> from, to;  ///< its range; default 0.5 and 1.5 x the base value
  /// Apex heights searched for the starting orbits [m]; default (l0 + 1e-4, y_start + 0.15).
  RangeValue range;
  std::vector<int> lim;                              ///< LIM dimensions at every stable point
  std::optional<int> lim_iterations;                 ///< trajectories per LIM (default Table 3)
  std::uint64_t seed = ContinuationOptions{}.seed;   ///< master seed of the LIM runs
  int threads = ContinuationOptions{}.threads;       ///< threads of the LIM pass (0: all)
  double max_step = ContinuationOptions{}.max_step;  ///< largest scaled arclength step
  Interrupt interrupt;
  decltype(ContinuationOptions::progress) progress;  ///< ContinuationOptions::progress

  /// Every option of the command, once: the CLI's and Python's options are built from it.
  static const FieldTable<ContinuationRequest>& fields();
  static const CommandDoc& doc();  ///< what the command computes and returns
};

/// A continuation as run: its controller, the options the request meant, the result.
struct ContinuationReport {
  Controller controller;
  ContinuationOptions options;
  double base_value = 0;  ///< the varied parameter's value on the controller's system
  ContinuationResult result;

  /// The CLI's --json object: controller, system, signal, parameter, base_value, range,
  /// branches (points and ends), bifurcations, apex_returns, rejected_steps.
  nlohmann::json to_json() const;
  /// The branch points as one table "branches" (n) in the columns of the CLI's --out CSV:
  /// branch, point, <parameter>, y_star [m], floquet, period [s], stable, LIMd (NaN where a
  /// point has none).
  std::vector<std::pair<std::string, ReportTable>> tables() const;
};

/// The request's options for controller `c` (the base value read from its system). Throws
/// InputError naming the field ("vary", "from/to", "range", "lim", "lim_iterations",
/// "max_step").
ContinuationOptions continuation_options(const ContinuationRequest& request, const Controller& c);

/// Continues the orbits of controller `c` (its signal frozen) with the options a request
/// meant (continuation_options). A continuation that could not deliver (or was interrupted)
/// is reported in result (its termination and message), not thrown.
ContinuationReport run_continuation(const Controller& c, const ContinuationOptions& options);

}  // namespace hopper
