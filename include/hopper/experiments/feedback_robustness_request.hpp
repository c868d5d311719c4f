#pragma once
// `hopper lim`, `hopper basin` and `hopper analyze --lim` of a feedback controller file, and
// Python's hopper.lim / hopper.basin / hopper.analyze(lim=True) of one: LimRequest's and
// BasinRequest's options read for a controller (feedback_lim.hpp, feedback_basin.hpp; docs/lim.md
// "Feedback controllers"). The orbit is the controller's own (setup_orbit). What is not defined
// for a controller yet is refused, naming the option: the verified LIM (--method verified), the
// feed-forward lanes (--wide-lanes). The reports have the feed-forward keys plus the controller's
// kind, its parameters and a_star (with activation dynamics).
#include <nlohmann/json.hpp>

#include "hopper/experiments/basin_request.hpp"
#include "hopper/experiments/feedback_request.hpp"
#include "hopper/experiments/lim_request.hpp"

namespace hopper {

/// DynIn LIM of the controller's orbit as the request asks (writing the history CSV when it has
/// one). A LIM that cannot be computed (an unstable orbit, an interrupt) is returned in
/// run.dynin (not ok, with its message); InputError for a request a controller cannot take.
LimRun run_feedback_lim(const FeedbackSetup& setup, const LimRequest& request,
                        const LimHooks& hooks = {});

/// LIM1, LIM2 and LIM3 of the orbit at Table 3 settings (the seed given), as analyze adds them:
/// {"LIM1", "LIM2", "LIM3", "limited_by_box": [keys limited by the Table 3 box]}. Throws
/// ComputationError when a dimension fails (an unstable orbit).
nlohmann::json feedback_lim_measures(const FeedbackSetup& setup, const FeedbackOrbit& orbit,
                                     std::uint64_t seed);

/// The brute-force basin of the controller's orbit as the request asks (writing the CSV when it
/// has an `out`); a failed or interrupted run is returned in run.result.
BasinRun run_feedback_basin(const FeedbackSetup& setup, const BasinRequest& request,
                            const BasinHooks& hooks = {});

}  // namespace hopper
