#pragma once
// `hopper continue --activation controller.json` and Python's hopper.continuation of a controller
// file: ContinuationRequest's options read for a feedback controller (feedback_continuation.hpp)
// — the parameter may be one of the controller's (G_F, u0, delay, ...) or a Table 1 one, the
// default range is 0.5 to 1.5 times the base value as for a profile — and the report and table
// both front ends print. The LIM at branch points and the start-height search are not defined for
// a controller (its one branch starts at its own orbit): those options are refused.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "hopper/experiments/continuation_request.hpp"
#include "hopper/experiments/feedback_continuation.hpp"
#include "hopper/experiments/feedback_request.hpp"
#include "hopper/experiments/report_table.hpp"

namespace hopper {

struct FeedbackContinuationReport {
  FeedbackSetup setup;
  FeedbackContinuationOptions options;
  FeedbackContinuationResult result;

  /// {"controller", "kind", "system", "parameter", "base_value", "range", "section_dimension",
  /// "points" [{<parameter>, y_star [m], a_star, multipliers [[re, im]], abs_floquet, period [s],
  /// stable}], "ends", "bifurcations" [{type, parameter, value, <parameter>, y_star, a_star,
  /// multipliers, bracket}], "apex_returns", "rejected_steps"}.
  nlohmann::json to_json() const;
  /// "branches": branch, point, <parameter>, y_star [m], a_star (with dynamics), abs_floquet,
  /// mu1_re, mu1_im (and mu2_re, mu2_im on the 2-D section), period [s], stable.
  std::vector<std::pair<std::string, ReportTable>> tables() const;
};

/// The request's options for a controller. Throws InputError naming the field ("vary",
/// "from/to", "range", "lim", "max_step").
FeedbackContinuationOptions feedback_continuation_options(const ContinuationRequest& request,
                                                          const FeedbackSetup& setup);

/// Continues the controller's orbit; a failed or interrupted continuation is in the result.
FeedbackContinuationReport run_feedback_continuation(const FeedbackSetup& setup,
                                                     const FeedbackContinuationOptions& options);

}  // namespace hopper
