#include "hopper/experiments/simulate_request.hpp"

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

const CommandDoc& SimulateRequest::doc() {
  static const CommandDoc d{
      "simulate", "simulate a controller and write the trajectory as CSV",
      "Simulates a controller apex to apex from a start apex height (default: the profile's\n"
      "orbit, else l0 + 0.08 m): every sample of the hybrid system, or one row per apex.\n",
      "a dict with the summary's keys (controller, system, start, hops, status, time [s],\n"
      "apex_heights [m], rows) and the trajectory as NumPy arrays t [s], y [m] (height = muscle\n"
      "length), ydot [m/s] (> 0 upward), ta [s] (controller time), a [1], force [N] and phase\n"
      "(\"flight_up\", \"flight_down\", \"stance\"); with apex_only=True one row per apex instead\n"
      "(arrays hop, t [s], y [m], period [s], hop_status; no apex_heights), up to 1e7 hops\n"
      "in memory; with out= the rows go to that CSV file (the CLI's, byte for byte) and no\n"
      "arrays are returned. A run that falls or sticks is a result (status says why), not an\n"
      "error; more than 1e7 samples raise ValueError.\n"};
  return d;
}

const FieldTable<SimulateRequest>& SimulateRequest::fields() {
  using R = SimulateRequest;
  using T = FieldType;
  static const FieldTable<R> table = {
      {"start", "--start", T::numbers, &R::start,
       "start state instead of an apex: y ydot ta (y in (0, l0 + 100] m, |ydot| <= 100 m/s, "
       "|ta| <= 100 s)",
       "", -1e3, 1e3, false, 3},
      {"hops", "--hops", T::integer, &R::hops,
       "number of apex-to-apex hops (at most 1e5 sampled, 1e8 with one row per apex)", "", 1,
       static_cast<double>(ranges::kMaxApexHops)},
      {"dt", "--dt", T::real, &R::dt,
       "sampling interval of the samples (at most 5e7 CSV rows, ~4 GB)", "s", ranges::kMinDt,
       ranges::kMaxDt},
      {"max_stance_time", "--max-stance-time", T::real, &R::max_stance_time,
       "a stance longer than this ends the run as stuck", "s", 0, ranges::kMaxStanceTime, true},
      {"apex_only", "--apex-only", T::flag, &R::apex_only,
       "one row per apex (hop, t, y, period, status) instead of samples"},
      {"out", "--out", T::text, &R::out, "CSV file of the rows (CLI default: stdout)"},
  };
  return table;
}

void SimulateRequest::check() const {
  check_fields(*this, fields());
  if (!apex_only && hops > ranges::kMaxSampledHops)
    throw InputError("hops", "must be in [1, " + short_number(ranges::kMaxSampledHops) +
                                 "] (up to " + short_number(ranges::kMaxApexHops) +
                                 " with one row per apex); got " + std::to_string(hops));
  if (!start.empty()) {
    // Finite and within the widest box here; against l0 once the system is known.
    const std::string problem =
        ranges::start_state_problem(start[0], start[1], start[2], ranges::kMaxHeight);
    if (!problem.empty()) throw InputError("start", problem);
  }
  if (!out.empty()) with_field("out", [&] { check_output_path(out); });
}

State SimulateRequest::start_state(const Controller& c) const {
  if (start.empty()) return State{c.start_height, 0.0, 0.0};
  const std::string problem =
      ranges::start_state_problem(start[0], start[1], start[2], c.system.parameters.l0);
  if (!problem.empty()) throw InputError("start", problem);
  return State{start[0], start[1], start[2]};
}

SimulationOptions SimulateRequest::options() const {
  SimulationOptions o;
  o.max_stance_time = max_stance_time;
  return o;
}

void SimulateRequest::check_samples(const Controller& c, const State& z0,
                                    double max_samples) const {
  const Hop first = next_apex(*c.model, *c.activation, z0, options());
  const double estimate = first.duration * static_cast<double>(hops) / dt;
  if (estimate > max_samples)
    throw InputError("hops/dt", std::to_string(hops) + " hops sampled every " + short_number(dt) +
                                    " s would give about " + short_number(estimate) +
                                    " samples, above the limit of " + short_number(max_samples) +
                                    ": raise dt or lower hops");
}

std::string SimulateRun::ended() const {
  if (status == HopStatus::apex) return "";
  return "the simulation ended: " + to_string(status) + " in hop " + std::to_string(hops) +
         " at t = " + short_number(time) + " s";
}

namespace {

/// The apex rows kept in memory, as the run's table.
struct ApexTable {
  std::vector<long long> hop;
  std::vector<double> t, y, period;
  std::vector<std::string> status;

  void add(long k, double t_end, const Hop& h) {
    hop.push_back(k);
    t.push_back(t_end);
    y.push_back(h.end.y);
    period.push_back(h.duration);
    status.push_back(to_string(h.status));
  }
  ReportTable table() && {
    const std::size_t n = hop.size();
    return {{n},
            {{"hop", "", std::move(hop)},
             {"t", "s", std::move(t)},
             {"y", "m", std::move(y)},
             {"period", "s", std::move(period)},
             {"hop_status", "", std::move(status)}}};
  }
};

}  // namespace

SimulateRun run_simulate(const Controller& c, const SimulateRequest& request,
                         const SimulateOutput& output) {
  request.check();
  SimulateRun run;
  run.start = request.start_state(c);
  const SimulationOptions opt = request.options();
  if (!request.apex_only) {
    request.check_samples(c, run.start, output.max_samples);
    const Simulation sim =
        simulate(*c.model, *c.activation, run.start, request.hops, opt, output.samples);
    run.report = simulation_report(c, run.start, sim, output.rows ? output.rows() : 0);
    run.status = sim.status;
    run.hops = static_cast<long>(sim.hops.size());
    run.time = sim.time;
    return run;
  }
  if (!output.apex && request.hops > kMaxKeptApexRows)
    throw InputError("hops", "at most " + short_number(kMaxKeptApexRows) +
                                 " apex rows are kept in memory (got " +
                                 std::to_string(request.hops) + "): write them to a file (out)");
  ApexTable kept;
  long hop_index = 0;
  const SimulationSummary sum = simulate_hops(
      *c.model, *c.activation, run.start, request.hops, opt, [&](const Hop& hop, double t_start) {
        ++hop_index;
        if (output.apex)
          output.apex(hop_index, t_start + hop.duration, hop);
        else
          kept.add(hop_index, t_start + hop.duration, hop);
        if (hop_index % 4096 == 0 && output.interrupt.requested()) {
          run.interrupted = true;  // stops the run (the front end says so)
          return false;
        }
        return true;
      });
  // The report of a sampled run without its list of apex heights (they are the rows).
  Simulation none;
  none.status = sum.status;
  none.time = sum.time;
  run.report = simulation_report(c, run.start, none, hop_index);
  run.report.erase("apex_heights");
  run.report["hops"] = sum.hops;
  run.status = sum.status;
  run.hops = sum.hops;
  run.time = sum.time;
  if (!output.apex) run.tables.push_back({"apexes", std::move(kept).table()});
  return run;
}

}  // namespace hopper
