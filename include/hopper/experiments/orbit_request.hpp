#pragma once
// What `hopper analyze` and `hopper symmetric` (and Python's hopper.analyze, hopper.symmetric)
// ask for beyond the controller, written once: each request's field table, its prose and the
// run both front ends call (the orbit, every measure, LIM1-3 on request; symmetric also saves
// the designed profile).
#include <cstdint>
#include <string>

#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/reports.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper {

struct AnalyzeRequest {
  bool lim = false;        ///< add LIM1-3 (Table 3 settings)
  std::uint64_t seed = 1;  ///< of the LIM runs

  static const FieldTable<AnalyzeRequest>& fields();
  static const CommandDoc& doc();
};

struct SymmetricRequest {
  std::string out;  ///< save the designed profile as JSON; empty: not saved
  bool lim = false;
  std::uint64_t seed = 1;

  static const FieldTable<SymmetricRequest>& fields();
  static const CommandDoc& doc();
  void check() const;  ///< the ranges and the output path (creating nothing)
};

/// The periodic orbit of `c` and every measure (analyze_report), after the request's checks.
OrbitReport run_analyze(const Controller& c, const AnalyzeRequest& request);
/// The same for the a_S controller `c` (symmetric_controller), with its design; saves the
/// profile (and records "profile" in the report) when the request has an `out`.
OrbitReport run_symmetric(const Controller& c, const SymmetricRequest& request);

}  // namespace hopper
