#include "hopper/experiments/lim_request.hpp"

#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

std::string to_string(LimMethod m) {
  switch (m) {
    case LimMethod::dynin:
      return "dynin";
    case LimMethod::verified:
      return "verified";
    case LimMethod::proof:
      return "proof";
  }
  return "?";
}

LimMethod parse_lim_method(const std::string& name) {
  if (name == "dynin") return LimMethod::dynin;
  if (name == "verified") return LimMethod::verified;
  if (name == "proof") return LimMethod::proof;
  throw InputError("method", "must be dynin, verified or proof (got " + quote_input(name) + ")");
}

// The table is written in parts, each field once: dim (both methods read it), the method,
// and each method's own fields (own_fields), which the other method refuses.
namespace {

using R = LimRequest;
using T = FieldType;

const FieldTable<R>& dim_field() {
  static const FieldTable<R> f = {{"dim", "--dim", T::integer, &R::dimension,
                                   "dimension: 1 (y), 2 (y, t_a), 3 (y, t_a, ydot)", "", 1, 3}};
  return f;
}

const FieldTable<R>& method_field() {
  static const FieldTable<R> f = {
      {"method", "--method", T::text, &R::method,
       "the algorithm (dynin: Habib's sampler, the paper's procedure, an upper estimate that "
       "can miss thin failing sets; verified: the largest ball whose every start converges, no "
       "failing set wider than --resolution missed, with a witness; proof: a computer-assisted "
       "lower "
       "bound of LIM1 by interval enclosures, with a certificate for hopper proof-check)",
       "", NAN, NAN, false, 0, "dynin|verified|proof"}};
  return f;
}

FieldTable<R> joined(std::initializer_list<const FieldTable<R>*> parts) {
  FieldTable<R> all;
  for (const FieldTable<R>* p : parts) all.insert(all.end(), p->begin(), p->end());
  return all;
}

}  // namespace

const FieldTable<R>& LimRequest::own_fields(LimMethod method) {
  static const FieldTable<R> dynin = {
      // --lim-iterations: the spelling of compare, sweep and continue, accepted here too.
      {"iterations", "--iterations,--lim-iterations", T::optional_integer, &R::iterations,
       "trajectories (default 500 for dim 1, else 1000)", "", 1, kLimMaxIterations},
      {"cells", "--cells", T::integer, &R::cells, "cells per dimension", "", 3, kLimMaxCells},
      {"seed", "--seed", T::integer, &R::seed, "random seed (same seed, same result)", "", 0,
       static_cast<double>(kMaxSeed)},
      {"scheme", "--scheme", T::text, &R::scheme, "initial conditions", "", NAN, NAN, false, 0,
       "bisection|random"},
      {"history", "--history", T::text, &R::history,
       "write R per trajectory as CSV (iteration, R, fate, samples, start_y, start_ta, "
       "start_ydot)"},
  };
  static const FieldTable<R> verified = {
      {"resolution", "--resolution", T::real, &R::resolution,
       "finest box side in y [m], t_a [s] and ydot [m/s]", "", 1e-6, 0.1},
      {"min_depth", "--min-depth", T::integer, &R::min_depth,
       "boxes larger than the region / 2^depth are never certified from their samples' hull "
       "(fewer: faster, coarser hulls)",
       "", 0, 12},
      {"max_samples", "--max-samples", T::integer, &R::max_samples,
       "first-hop samples at most (~48 bytes each); when spent, the radius certified so far is "
       "the result, a lower bound, and the run fails with that reason",
       "", 100, static_cast<double>(kVerifiedLimMaxSamples)},
      {"falsify", "--falsify", T::integer, &R::falsify,
       "try this many starts (0: none, else at least 10) inside the verified ball, where a "
       "certifier is weakest (witness direction, l0, activation breakpoints, random); one that "
       "does not converge is an error with the command that reproduces it",
       "", 0, 1e7},
      {"wide_lanes", "--wide-lanes", T::flag, &R::wide_lanes,
       "four returns per AVX2 operation (FMA, glibc's vector exp): faster, within rounding of "
       "the default's odeint bits; the result's \"lanes\" says which ran"},
  };
  static const FieldTable<R> proof = {
      {"certificate", "--certificate", T::text, &R::certificate,
       "write the proof's certificate (JSON, format hopper-lim-proof) here, for hopper "
       "proof-check"},
      {"proof_seconds", "--proof-seconds", T::real, &R::proof_seconds,
       "wall time of the proof at most (what is proven by then is the result) [s]", "", 0.1, 86400},
      {"proof_boxes", "--proof-boxes", T::integer, &R::proof_boxes,
       "set enclosures of the proof at most: a budget that gives the same result on any machine "
       "(with --proof-seconds as large as it needs)",
       "", 1, 10000000},
  };
  if (method == LimMethod::proof) return proof;
  return method == LimMethod::verified ? verified : dynin;
}

const FieldTable<R>& LimRequest::method_fields(LimMethod method) {
  static const FieldTable<R> dynin = joined({&dim_field(), &own_fields(LimMethod::dynin)});
  static const FieldTable<R> verified = joined({&dim_field(), &own_fields(LimMethod::verified)});
  static const FieldTable<R> proof = joined({&dim_field(), &own_fields(LimMethod::proof)});
  if (method == LimMethod::proof) return proof;
  return method == LimMethod::verified ? verified : dynin;
}

const FieldTable<R>& LimRequest::fields() {
  static const FieldTable<R> table =
      joined({&dim_field(), &own_fields(LimMethod::dynin), &method_field(),
              &own_fields(LimMethod::verified), &own_fields(LimMethod::proof)});
  return table;
}

const CommandDoc& LimRequest::doc() {
  static const CommandDoc d{
      "lim", "local integrity measure LIM1/2/3 by the DynIn iterative algorithm or verified",
      "The local integrity measure LIM1/2/3 of the stable periodic orbit (docs/lim.md): the\n"
      "weighted distance (Table 3 weights and box) from the fixed point to the nearest start\n"
      "that does not converge, by Habib's DynIn iterative algorithm (section 2.5, Table 3), an\n"
      "upper estimate; the verified method (`hopper lim --method verified`,\n"
      "hopper.verified_lim) certifies its ball. Each method refuses the other's options. A\n"
      "feedback controller file (docs/controllers.md) takes the DynIn method: its starts begin\n"
      "with the orbit's apex activation a* (docs/lim.md, \"Feedback controllers\"); the report\n"
      "adds kind, feedback, a_star, multipliers and abs_floquet.\n",
      "a dict with the report's keys (LIM<dim> [1, weighted distance: 1/m^2, 1/s^2, s^2/m^2],\n"
      "y_star [m], dimension, R_initial, limited_by_box (no start inside the box diverged\n"
      "closer than its edge: the value is the box's, an upper estimate of nothing; see\n"
      "verified_lim), trajectories, converging_trajectories, apex_returns, converging_cells,\n"
      "diverging_cells, cells, seed, scheme, closest_diverging {y [m], ta [s], ydot [m/s]})\n"
      "and \"history\": NumPy arrays iteration, R, fate, samples,\n"
      "start_y [m], start_ta [s], start_ydot [m/s] (the CSV history= writes). progress is\n"
      "called after every trajectory, with its iteration, R, fate and samples beside. An orbit\n"
      "that is not a stable fixed point gives a RuntimeWarning. The GIL is released; Ctrl-C\n"
      "stops the call (KeyboardInterrupt) once the library polls it.\n"};
  return d;
}

const CommandDoc& LimRequest::verified_doc() {
  static const CommandDoc d{
      "lim",
      "verified local integrity measure LIM1/2/3",
      "The verified LIM1/2/3 (docs/lim.md): the radius of the largest ball (Table 3 weights\n"
      "and box) around the fixed point whose every start converges, no failing set wider than\n"
      "`resolution` missed, with a witness. A run that cannot certify its value (a spent\n"
      "max_samples), or whose ball the falsifier breaks, raises ComputationError.\n",
      "a dict with the report's keys (LIM<dim>_verified [1, weighted distance], y_star [m],\n"
      "R_initial, limited_by_box (no uncertified start inside the Table 3 box), witness\n"
      "{confirmed, y, ta, ydot, distance, fate, first_apex}, section_bound, section {lower,\n"
      "upper, radius, contraction_radius, jumps}, resolution, samples, apex_returns, lanes;\n"
      "beside the strict radius: LIM<dim> (DynIn's), basin_stability {dynin_ball, table3_box:\n"
      "{fraction, lower, upper (95 % Wilson), samples, converged, region, radius, seed}},\n"
      "thinnest_failing_set [m] and, with falsify, falsifier {tried, failed, radius,\n"
      "counterexamples}). progress is called after every batch of boxes: done of total =\n"
      "1000 is the distance certified as a share of the radius' current upper bound, with\n"
      "certified, bound, samples and max_samples beside. The GIL is released; Ctrl-C stops\n"
      "the call once the library polls it.\n",
      "verified_lim",
      "hopper lim --method verified --json"};
  return d;
}

const CommandDoc& LimRequest::proof_doc() {
  static const CommandDoc d{
      "lim",
      "proven lower bound of LIM1",
      "A proven lower bound r_proof of LIM1 (docs/proof.md): every start of [y* - r_proof,\n"
      "y* + r_proof] (within the box y >= l0) is enclosed, with every rounding error accounted\n"
      "for, until it enters a trapping interval T around y* on which the apex map is a proven\n"
      "contraction (P(T) inside T, |P'| < 1). Bounded by proof_seconds: what is proven by then\n"
      "is the result. With certificate a file is written that hopper.proof_check re-verifies.\n",
      "a dict with the report's keys (method \"proof\", dimension 1, r_proof [1, m], y_star [m],\n"
      "proven, trap [lo, hi] [m], derivative_bound, proven_interval [lo, hi] [m], lower_gap [m],\n"
      "boxes, enclosures, steps, widest_image [m], seconds, unproven (why each side stopped),\n"
      "certificate (its path or None)). RuntimeError when no trapping interval is proven.\n",
      "proven_lim",
      "hopper lim --method proof --json"};
  return d;
}

LimRequest LimRequest::for_method(LimMethod method) {
  LimRequest r;
  r.method = to_string(method);
  if (method == LimMethod::verified) r.dimension = 2;
  return r;
}

LimMethod LimRequest::lim_method() const { return parse_lim_method(method); }

LimOptions LimRequest::dynin_options() const {
  LimOptions opt;
  opt.dimension = dimension;
  opt.cells = cells;
  opt.iterations = iterations;
  opt.seed = seed;
  opt.scheme = with_field("scheme", [&] { return parse_lim_scheme(scheme); });
  opt.validate();
  return opt;
}

VerifiedLimOptions LimRequest::verified_options() const {
  VerifiedLimOptions opt;
  opt.lim.dimension = dimension;
  opt.resolution = {resolution, resolution, resolution};
  opt.min_depth = min_depth;
  opt.max_samples = max_samples;
  opt.lim.simulation.wide_lanes = wide_lanes;
  opt.whole_section = true;  // the report shows the section basin and its failing sets
  opt.validate();
  return opt;
}

LimProofOptions LimRequest::proof_options() const {
  if (dimension != 1)
    throw InputError("dim", "--method proof proves LIM1 only: --dim " + std::to_string(dimension) +
                                " is not yet supported");
  LimProofOptions opt;
  opt.max_seconds = proof_seconds;
  opt.max_boxes = proof_boxes;
  const std::string bad = opt.check();
  if (!bad.empty()) throw InputError("method", bad);
  return opt;
}

void LimRequest::check() const {
  check_fields(*this, fields());
  const LimMethod m = lim_method();
  const LimRequest defaults;
  for (const LimMethod other : {LimMethod::dynin, LimMethod::verified, LimMethod::proof}) {
    if (other == m) continue;
    for (const auto& f : own_fields(other))
      if (field_text(*this, f) != field_text(defaults, f))
        throw InputError(f.name, "not read by --method " + to_string(m) +
                                     " (it is an option of --method " + to_string(other) + ")");
  }
  if (falsify != 0 && falsify < 10)
    throw InputError("falsify", "must be 0 or lie in [10, 1e7] starts");
  if (!history.empty()) with_field("history", [&] { check_output_path(history); });
  if (!certificate.empty()) with_field("certificate", [&] { check_output_path(certificate); });
  if (m == LimMethod::verified)
    verified_options();
  else if (m == LimMethod::proof)
    proof_options();
  else
    dynin_options();
}

std::string LimRun::key() const {
  if (method == LimMethod::proof) return "r_proof";
  const int d = method == LimMethod::verified ? verified.dimension : options.dimension;
  return "LIM" + std::to_string(d) + (method == LimMethod::verified ? "_verified" : "");
}

std::optional<std::string> unstable_orbit_warning(const FixedPoint& orbit) {
  if (std::abs(orbit.slope) < 1) return std::nullopt;
  char text[160];
  std::snprintf(text, sizeof text,
                "the periodic orbit at y* = %.6f m has |P'| = %.3f >= 1: not a stable fixed point",
                orbit.y, std::abs(orbit.slope));
  return std::string(text);
}

namespace {

/// Beside the strict radius of a verified run: DynIn's radius at Table 3 settings (the paper's
/// value, an upper estimate), the basin stability over its ball and over the Table 3 box, and
/// the narrowest stretch of the section inside that ball that is not certified to converge.
void add_basin_stability(LimRun& run, const Controller& c, const LimOptions& verified_lim,
                         const Interrupt& interrupt) {
  LimOptions dynin = verified_lim;
  dynin.interrupt = interrupt;
  const LimResult d = compute_lim(*c.model, *c.activation, run.orbit.y, dynin);
  const double radius = d.ok() ? d.lim : 0.0;
  const BasinStabilities bs = measure_basin_stabilities(
      *c.model, *c.activation, run.orbit.y, dynin, radius, run.verified.section.contraction_radius);
  nlohmann::json& r = run.report;
  const std::string key = "LIM" + std::to_string(verified_lim.dimension);
  r[key] = d.ok() ? nlohmann::json(d.lim) : nlohmann::json();
  r["basin_stability"] = {
      {"dynin_ball", bs.ball.ok() ? basin_stability_json(bs.ball) : nlohmann::json()},
      {"table3_box", bs.box.ok() ? basin_stability_json(bs.box) : nlohmann::json()}};
  const double half = radius / std::sqrt(verified_lim.weight_y);
  const double thin =
      thinnest_uncertified_run(run.verified.section, run.orbit.y - half, run.orbit.y + half);
  r["thinnest_failing_set"] = std::isfinite(thin) ? nlohmann::json(thin) : nlohmann::json();
  run.apex_returns_beside = d.apex_returns + bs.ball.apex_returns + bs.box.apex_returns;
}

/// The falsifier on the verified ball, pressing on its witness and, for LIM3, on the 2-D
/// witness; a counterexample is reported with the command that reproduces it.
void add_falsification(LimRun& run, const Controller& c, const LimRequest& request,
                       const VerifiedLimOptions& verified, const Interrupt& interrupt) {
  FalsifierOptions fo;
  fo.lim = verified.lim;
  fo.lim.interrupt = interrupt;
  fo.radius = run.verified.lim;
  fo.budget = request.falsify;
  fo.seed = request.seed;
  fo.neighbourhood = run.verified.section.contraction_radius;
  if (!run.verified.limited_by_box) fo.witnesses.push_back(run.verified.witness.start);
  if (request.dimension == 3) {
    VerifiedLimOptions plane = verified;
    plane.lim.dimension = 2;
    const VerifiedLimResult v2 = compute_verified_lim(*c.model, *c.activation, run.orbit.y, plane);
    if (v2.ok() && !v2.limited_by_box) fo.witnesses.push_back(v2.witness.start);
  }
  run.falsification = falsify_lim(*c.model, *c.activation, run.orbit.y, fo);
  const Falsification& f = run.falsification;
  // The command that replays a counterexample (simulate takes y, ydot, t_a).
  auto replay = [](const Counterexample& x) {
    char text[200];
    std::snprintf(text, sizeof text, "simulate --start %.17g %.17g %.17g --hops 300", x.start[0],
                  x.start[2], x.start[1]);
    return std::string(text);
  };
  nlohmann::json found = nlohmann::json::array();
  for (const Counterexample& x : f.counterexamples) {
    found.push_back({{"y", x.start[0]},
                     {"ta", x.start[1]},
                     {"ydot", x.start[2]},
                     {"distance", x.distance},
                     {"fate", to_string(x.fate)},
                     {"target", x.target},
                     {"reproduce", replay(x)}});
  }
  run.report["falsifier"] = {{"tried", f.tried},    {"failed", f.failed},
                             {"radius", fo.radius}, {"counterexamples", found},
                             {"ok", f.ok()},        {"message", f.message}};
  if (f.ok() && !f.counterexamples.empty()) {
    const Counterexample& x = f.counterexamples.front();
    char text[300];
    std::snprintf(text, sizeof text,
                  "falsifier: %ld of %ld starts inside the verified ball do not converge; the "
                  "nearest (%s), y %.17g m, t_a %.17g s, ydot %.17g m/s at %.6f < %.6f, %s: "
                  "reproduce with `hopper ",
                  f.failed, f.tried, x.target.c_str(), x.start[0], x.start[1], x.start[2],
                  x.distance, fo.radius, to_string(x.fate).c_str());
    run.counterexample = text + replay(x) + "` and the same controller, and please report it";
  }
}

}  // namespace

ReportTable lim_history_table(const std::vector<LimIteration>& history) {
  const std::size_t n = history.size();
  std::vector<long long> iteration(n), samples(n);
  std::vector<double> estimate(n), y(n), ta(n), ydot(n);
  std::vector<std::string> fate(n);
  for (std::size_t i = 0; i < n; ++i) {
    const LimIteration& h = history[i];
    iteration[i] = h.iteration;
    samples[i] = h.samples;
    estimate[i] = h.R;
    fate[i] = to_string(h.fate);
    y[i] = h.start[0];
    ta[i] = h.start[1];
    ydot[i] = h.start[2];
  }
  return {{n},
          {{"iteration", "", iteration},
           {"R", "", estimate},
           {"fate", "", fate},
           {"samples", "", samples},
           {"start_y", "m", y},
           {"start_ta", "s", ta},
           {"start_ydot", "m/s", ydot}}};
}

LimRun run_lim(const Controller& c, const LimRequest& request, const LimHooks& hooks) {
  request.check();  // before the orbit search
  const bool verified = request.lim_method() == LimMethod::verified;
  LimRun run;
  run.method = request.lim_method();
  if (run.method == LimMethod::proof) {
    LimProofOptions proof_options = request.proof_options();
    proof_options.interrupt = hooks.interrupt;
    run.orbit = controller_orbit(c);
    run.orbit_warning = unstable_orbit_warning(run.orbit);
    if (run.orbit_warning && hooks.warn) hooks.warn(*run.orbit_warning);
    run.proof = prove_lim1(*c.model, *c.activation, run.orbit.y, proof_options);
    if (!request.certificate.empty() && run.proof.proven)
      write_json_file(request.certificate, run.proof.certificate);
    run.report = lim_proof_report(c, run.orbit, run.proof, request.certificate);
    return run;
  }
  VerifiedLimOptions verified_options;
  if (verified) {
    verified_options = request.verified_options();
    verified_options.lim.interrupt = hooks.interrupt;
    verified_options.progress = hooks.verified_progress;
  } else {
    run.options = request.dynin_options();
    run.options.interrupt = hooks.interrupt;
    run.options.progress = hooks.progress;
  }
  run.orbit = controller_orbit(c);
  run.orbit_warning = unstable_orbit_warning(run.orbit);
  if (run.orbit_warning && hooks.warn) hooks.warn(*run.orbit_warning);
  if (verified) {
    run.verified = compute_verified_lim(*c.model, *c.activation, run.orbit.y, verified_options);
    const Termination t = run.verified.termination;
    if (t != Termination::interrupted && t != Termination::failure) {
      run.report = verified_lim_report(c, run.orbit, run.verified);
      add_basin_stability(run, c, verified_options.lim, hooks.interrupt);
      if (request.falsify > 0 && run.verified.ok())
        add_falsification(run, c, request, verified_options, hooks.interrupt);
    }
    return run;
  }
  run.dynin = compute_lim(*c.model, *c.activation, run.orbit.y, run.options);
  if (!run.dynin.ok()) return run;
  run.report = lim_report(c, run.orbit, run.options, run.dynin);
  if (!request.history.empty()) {
    run.dynin.write_history_csv(request.history);
    run.report["history"] = request.history;
  }
  run.tables = {{"history", lim_history_table(run.dynin.history)}};
  return run;
}

}  // namespace hopper
