#pragma once
// What `hopper lim` and Python's hopper.lim / hopper.verified_lim ask for, written once
// (LimRequest::fields: the table every front end builds its options from), and the one place
// that decides what it means: the method (Habib's DynIn sampler or the verified branch and
// bound), the options each reads (another method refuses them) and their checks, the periodic
// orbit both start from and the warning when that orbit is not a stable one, and the report
// and tables both front ends print.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/analysis/falsifier.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/lim_proof.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper {

enum class LimMethod { dynin, verified, proof };
std::string to_string(LimMethod m);                   ///< "dynin" | "verified" | "proof"
LimMethod parse_lim_method(const std::string& name);  ///< throws InputError("method", ...)

struct LimRequest {
  std::string method = "dynin";   ///< dynin | verified | proof (parse_lim_method)
  int dimension = 1;              ///< 1 (y), 2 (y, t_a), 3 (y, t_a, ydot)
  std::optional<int> iterations;  ///< dynin: trajectories (LimOptions::effective_iterations)
  int cells = LimOptions{}.cells;
  std::uint64_t seed = LimOptions{}.seed;
  std::string scheme = "bisection";  ///< dynin: "bisection" | "random"
  std::string history;  ///< dynin: the per-trajectory history as CSV; empty: not written
  double resolution = VerifiedLimOptions{}.resolution[0];  ///< verified: finest box side
  int min_depth = VerifiedLimOptions{}.min_depth;          ///< verified
  long max_samples = VerifiedLimOptions{}.max_samples;     ///< verified: first-hop samples
  /// verified: starts the falsifier (falsifier.hpp) tries inside the verified ball; 0: none.
  long falsify = 0;
  bool wide_lanes = false;  ///< verified: SimulationOptions::wide_lanes for its samples
  std::string certificate;  ///< proof: where the certificate is written; empty: not written
  double proof_seconds = LimProofOptions{}.max_seconds;  ///< proof: wall time at most [s]
  long proof_boxes = LimProofOptions{}.max_boxes;        ///< proof: set enclosures at most

  /// Every option of `hopper lim`, once: dim, method and each method's own_fields.
  static const FieldTable<LimRequest>& fields();
  /// The options only `method` reads: the other method refuses them unless at their default
  /// (a replayed configuration sets every option).
  static const FieldTable<LimRequest>& own_fields(LimMethod method);
  /// What a front end offering the one method takes: dim and own_fields(method) (Python's
  /// hopper.lim and hopper.verified_lim, the method chosen by the function).
  static const FieldTable<LimRequest>& method_fields(LimMethod method);
  /// The request a front end offering the one method starts from: `method` set and, for
  /// the verified one, LIM2 (hopper.verified_lim's default since it exists; the CLI's --dim
  /// is 1 for both methods).
  static LimRequest for_method(LimMethod method);
  static const CommandDoc& doc();           ///< `hopper lim` and hopper.lim (DynIn)
  static const CommandDoc& verified_doc();  ///< hopper.verified_lim
  static const CommandDoc& proof_doc();     ///< hopper.proven_lim

  LimMethod lim_method() const;  ///< throws InputError("method")
  /// The DynIn options (dimension, cells, iterations, seed, scheme), checked: InputError
  /// naming the field ("scheme", ...) for a bad one.
  LimOptions dynin_options() const;
  /// The verified options (dimension, resolution on every axis, min_depth, max_samples),
  /// checked.
  VerifiedLimOptions verified_options() const;
  /// The proof's options (lim_proof.hpp), checked; --dim 2 and 3 are refused ("not yet").
  LimProofOptions proof_options() const;
  /// Every check (the fields' ranges, an option the method does not read, the history path,
  /// the method's options), before the (slower) controller design.
  void check() const;
};

/// What the front ends print: the report and, for the text output, the results themselves.
struct LimRun {
  LimMethod method = LimMethod::dynin;
  FixedPoint orbit;
  /// Set when the orbit LIM starts from is not a stable fixed point (|P'| >= 1): LIM is then
  /// computed but measures no basin; the front ends show it as a warning.
  std::optional<std::string> orbit_warning;
  LimOptions options;          ///< dynin: the options run (with the effective iterations)
  LimResult dynin;             ///< method dynin
  VerifiedLimResult verified;  ///< method verified
  LimProofResult proof;        ///< method proof
  /// lim_report / verified_lim_report; a verified report also holds DynIn's value, the basin
  /// stability of its ball and of the Table 3 box, and the thinnest failing set found.
  nlohmann::json report;
  long apex_returns_beside = 0;  ///< spent on those (verified method)
  Falsification falsification;   ///< verified with falsify > 0
  /// Set when the falsifier found a start inside the ball that does not converge: the
  /// report's value is then a bug (a counterexample with the command that reproduces it).
  std::optional<std::string> counterexample;
  /// dynin: "history" (iteration, R, fate, samples, start_y [m], start_ta [s], start_ydot
  /// [m/s]: one row per trajectory, the CSV of LimRequest::history).
  std::vector<std::pair<std::string, ReportTable>> tables;
  /// "LIM<d>", "LIM<d>_verified" or "r_proof".
  std::string key() const;
};

/// Hooks a front end adds to the run: the stop flag it polls, progress after every DynIn
/// trajectory (for display only), and the orbit warning as soon as the orbit is known (before
/// the LIM, which can take a while; it is also kept in LimRun::orbit_warning).
struct LimHooks {
  Interrupt interrupt;
  std::function<void(const LimIteration&, int total)> progress;
  /// The verified method's progress after every batch of boxes (for display only).
  std::function<void(const VerifiedLimProgress&)> verified_progress;
  std::function<void(const std::string&)> warn;
};

/// Checks the request, finds the orbit of `c` (controller_orbit) and computes the requested
/// LIM from it; a DynIn run writes the history CSV when asked (the report's "history" then
/// names it). A run that ends early (interrupted, or a failure) is returned as such in
/// dynin/verified, with the report built only when the run completed or ended as a result
/// (not ok()).
LimRun run_lim(const Controller& c, const LimRequest& request, const LimHooks& hooks = {});

/// The DynIn log as a report's table: one row per trajectory (iteration, R, fate, samples,
/// start_y [m], start_ta [s], start_ydot [m/s]).
ReportTable lim_history_table(const std::vector<LimIteration>& history);

/// The warning of LimRun::orbit_warning for an orbit, or nothing when it is stable.
std::optional<std::string> unstable_orbit_warning(const FixedPoint& orbit);

}  // namespace hopper
