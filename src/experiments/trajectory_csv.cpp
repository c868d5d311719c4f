#include "hopper/experiments/trajectory_csv.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "hopper/common/errors.hpp"

namespace hopper {

TrajectoryCsv::TrajectoryCsv(std::ostream& os, double dt, Interrupt interrupt)
    : csv_(os, {"t", "y", "ydot", "ta", "a", "force", "phase"}), interrupt_(interrupt) {
  sample_dt = dt;
}

void TrajectoryCsv::add(double t, const State& z, Phase phase, double a, double force) {
  if (++rows > kMaxCsvRows)
    throw InputError("hops/dt", "the trajectory exceeds " + std::to_string(kMaxCsvRows) +
                                    " rows (~4 GB): raise dt or lower hops");
  if (rows % 4096 == 0 && interrupt_.requested())
    throw Interrupted("simulate interrupted after " + std::to_string(rows) + " rows");
  csv_.number(t).number(z.y).number(z.ydot).number(z.ta).number(a).number(force);
  csv_.text(to_string(phase)).end_row();
}

ApexCsv::ApexCsv(std::ostream& os) : os_(os) {
  os_ << csv_preamble(std::vector<std::string>{"hop", "t", "y", "period", "hop_status"});
}

void ApexCsv::add(long hop, double t_end, const Hop& h) {
  char row[160];
  const int n = std::snprintf(row, sizeof row, "%ld,%.10g,%.10g,%.10g,%s\n", hop, t_end, h.end.y,
                              h.duration, to_string(h.status).c_str());
  buf_.append(row, static_cast<std::size_t>(std::min<int>(n, sizeof row - 1)));
  ++rows;
  if (buf_.size() > (1 << 16)) flush();
}

void ApexCsv::flush() {
  os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
  buf_.clear();
}

SimulateRun simulate_to_csv(const Controller& c, const SimulateRequest& request, std::ostream& os,
                            Interrupt interrupt) {
  SimulateOutput output;
  output.interrupt = interrupt;
  std::optional<ApexCsv> apex_rows;
  std::optional<TrajectoryCsv> samples;
  if (request.apex_only) {
    apex_rows.emplace(os);
    output.apex = [&](long hop, double t_end, const Hop& h) { apex_rows->add(hop, t_end, h); };
  } else {
    samples.emplace(os, request.dt, interrupt);
    output.samples = &*samples;
    output.rows = [&] { return samples->rows; };
    output.max_samples = kMaxCsvRows;
  }
  SimulateRun run = run_simulate(c, request, output);
  if (apex_rows) apex_rows->flush();
  if (run.interrupted)
    throw Interrupted("simulate interrupted after " + std::to_string(run.hops) + " hops");
  return run;
}

}  // namespace hopper
