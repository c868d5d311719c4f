// `hopper proof-check CERT`: re-verifies a LIM1 proof certificate (docs/proof.md). Exit 0:
// accepted; 1: rejected, the first failed check as the error line; 2: not a certificate.
#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/proof_check_request.hpp"
#include "request_options.hpp"

namespace hopper::cli {
namespace {

int run_proof_check_command(const ProofCheckRequest& request) {
  const ProofCheckRun run = run_proof_check(request);
  if (global_flags().json) {
    print_json(run.report);
  } else {
    std::printf(
        "certificate %s: %s (%ld boxes re-verified in %.2f s, r_proof %.6g around y* = "
        "%.6f m)\n",
        request.certificate.c_str(), run.check.accepted ? "accepted" : "rejected", run.check.boxes,
        run.check.seconds, run.report["r_proof"].get<double>(), run.report["y_star"].get<double>());
  }
  if (!run.check.accepted) {
    std::fflush(stdout);  // the verdict before the line that says why
    throw ComputationError("certificate rejected: " + run.check.reason);
  }
  return 0;
}

const CommandRegistrar register_proof_check(ProofCheckRequest::doc(), [](CLI::App& sub) -> Runner {
  auto options = std::make_shared<RequestOptions<ProofCheckRequest>>();
  options->add_to(sub, ProofCheckRequest::fields());
  return [options] { return run_proof_check_command(options->request()); };
});

}  // namespace
}  // namespace hopper::cli
