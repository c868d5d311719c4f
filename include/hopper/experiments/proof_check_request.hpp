#pragma once
// `hopper proof-check CERT`: re-verifies a LIM1 proof certificate (analysis/lim_proof.hpp)
// independently of the search that made it. The system and the profile come from the
// certificate itself; the verdict is the checker's, with the first failed check.
#include <nlohmann/json.hpp>
#include <string>

#include "hopper/analysis/lim_proof.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper {

struct ProofCheckRequest {
  std::string certificate;  ///< the certificate file (JSON, format hopper-lim-proof)
  /// The command's one option (positional in the CLI), as both front ends read it.
  static const FieldTable<ProofCheckRequest>& fields();
  static const CommandDoc& doc();
};

struct ProofCheckRun {
  LimProofCheck check;
  /// {"certificate", "accepted", "reason", "boxes", "seconds", "r_proof", "y_star"}.
  nlohmann::json report;
};

/// Reads the certificate and checks it. InputError (a bad input, exit 2) when the file cannot
/// be read, is not JSON or not a hopper-lim-proof certificate, or names no system or profile
/// this build knows; a certificate that fails a check is a result (check.accepted false).
ProofCheckRun run_proof_check(const ProofCheckRequest& request);

}  // namespace hopper
