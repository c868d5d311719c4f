#pragma once
// `hopper returnmap --activation controller.json` and Python's hopper.return_map of a controller
// file (feedback_request.hpp): the apex map of a feedback controller scanned over a range of
// heights. Without activation dynamics the section is y alone and this is the whole map; with
// dynamics the section is (y, a) and the scan is its slice at the orbit's apex activation a*,
// P(y, a*) = (next_apex, next_a): both columns are reported, and the orbit (y*, a*) with its
// multipliers is in the report. The scan's heights and grid are ReturnMapRequest's; the proven
// enclosure (--enclose) and the feed-forward lanes (--wide-lanes) are refused for a controller.
#include "hopper/experiments/feedback_request.hpp"
#include "hopper/experiments/return_map_request.hpp"

namespace hopper {

/// Scans the controller's apex map as the request asks (default range around its orbit, as for
/// a profile) and writes the CSV when it has an `out`: columns y [m], next_apex [m], next_a
/// (with dynamics), period [s], status. The report: controller, kind, system, feedback, range,
/// points, section ("y" | "y at a = a*"), y_star, a_star, multipliers, abs_floquet, stable,
/// crossings (heights where P(y) - y changes sign on the scan, refined by bisection: the 1-D
/// map's fixed points; on a 2-D section only where the slice crosses the diagonal), out.
/// Throws InputError naming the field ("range", "points", "out", "enclose", "wide_lanes") and
/// ComputationError when the controller has no orbit from its start.
ReturnMapRun run_feedback_return_map(const FeedbackSetup& setup, const ReturnMapRequest& request);

}  // namespace hopper
