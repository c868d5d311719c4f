#pragma once
// Feedback controllers (reflex, combined: model/feedback_controller.hpp) at the front door: the
// controller file both front ends read, and `hopper analyze` of one (Python's hopper.analyze).
// A controller file is JSON
//
//     {"format": "hopper-controller", "format_version": 1,
//      "system": {"fl": .., "fv": .., "parameters": {..}},      (optional: else --fl/--fv/--param)
//      "controller": {"kind": "reflex" | "combined", ..},        (FeedbackController::to_json)
//      "start": {"y": .., "a": ..},                              (optional: where the search
//      starts) "provenance": {..}}
//
// so that a feed-forward profile file ("format": "hopper-profile") stays valid as it is and the
// two cannot be confused. Commands other than analyze refuse a controller file with a clear
// message (profile_io.cpp) until they measure feedback controllers too.
#include <complex>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/orbit_request.hpp"
#include "hopper/model/feedback_controller.hpp"

namespace hopper {

/// A feedback controller ready to analyse: its system, the controller and where the search for
/// its periodic orbit starts.
struct FeedbackSetup {
  SystemSpec system;
  std::shared_ptr<const HopperModel> model;
  FeedbackController controller;
  std::string label;          ///< the file name
  FeedbackApex start;         ///< the search's start (y [m]; a with activation dynamics)
  nlohmann::json provenance;  ///< the file's provenance block, if any
};

/// True when `path` is a JSON file whose "format" is "hopper-controller" (a CSV or a profile
/// file: false). Reads the file; an unreadable or malformed file is false here, and the reader
/// that follows names the problem.
bool is_controller_file(const std::string& path);

/// Reads a controller file on its recorded system (or `default_system` when it records none)
/// with `overrides` applied (the CLI's --fl/--fv/--param), or on `system` when given (Python's
/// system=). The search starts at y0 if given (in (l0, l0 + kMaxApexRise]), else at the file's
/// "start", else at default_start_height with the activation the flight's stimulation holds at
/// steady state. Throws InputError naming the file and the field.
FeedbackSetup load_controller_file(const std::string& path, const SystemOverrides& overrides,
                                   const SystemSpec& default_system, std::optional<double> y0 = {},
                                   const std::optional<SystemSpec>& system = {});

/// The controller's periodic orbit from the setup's start (find_feedback_orbit); throws
/// ComputationError naming the file when there is none.
FeedbackOrbit setup_orbit(const FeedbackSetup& setup);

/// Multipliers as the reports write them: [[re, im], ...].
nlohmann::json multipliers_json(const std::vector<std::complex<double>>& multipliers);

/// `hopper analyze` of a feedback controller: {"controller", "kind", "system", "feedback" (the
/// controller's parameters), "y_star" [m], "a_star" (with dynamics), "section_dimension",
/// "multipliers" ([re, im] of the apex map's), "abs_floquet" (the largest |multiplier|),
/// "stable", "jacobian" (variational | finite_differences), "y_max" [m], "period" [s],
/// "frequency" [Hz], "W_CE" [J], "P_H", "P_W", "touchdown_time_s", "takeoff_time_s",
/// "newton_iterations", "residual"}. The measures a feed-forward analyze adds (C_EL, TV_a, a_max,
/// LIM) are not defined here yet: lim=true is refused. Throws ComputationError when no periodic
/// orbit is found from the start.
nlohmann::json run_feedback_analyze(const FeedbackSetup& setup, const AnalyzeRequest& request);

}  // namespace hopper
