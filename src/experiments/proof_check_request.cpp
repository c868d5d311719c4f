#include "hopper/experiments/proof_check_request.hpp"

#include <fstream>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/model/force_length.hpp"
#include "hopper/model/force_velocity.hpp"

namespace hopper {

const FieldTable<ProofCheckRequest>& ProofCheckRequest::fields() {
  // "certificate" without dashes: the CLI takes it as its positional argument.
  static const FieldTable<ProofCheckRequest> table = {
      {"certificate", "certificate", FieldType::text, &ProofCheckRequest::certificate,
       "the certificate (JSON) written by hopper lim --method proof --certificate"},
  };
  return table;
}

const CommandDoc& ProofCheckRequest::doc() {
  static const CommandDoc d{
      "proof-check", "re-verify a LIM1 proof certificate (hopper lim --method proof)",
      "Re-verifies a certificate written by `hopper lim --method proof --certificate FILE`\n"
      "(docs/proof.md): every box's enclosure of the apex map is recomputed and must lie in the\n"
      "interval it claims, T must map into itself with |P'| < 1, and the boxes must cover the\n"
      "proven ball. Exit 0: accepted; 1: rejected (the first failed check is the error line);\n"
      "2: not a readable certificate.\n",
      "a dict {certificate, accepted, reason (the first failed check, empty when accepted),\n"
      "boxes, seconds, r_proof, y_star}; a rejected certificate is a result (accepted False),\n"
      "not an exception; a file that is not a certificate raises ValueError.\n",
      "proof_check"};
  return d;
}

ProofCheckRun run_proof_check(const ProofCheckRequest& request) {
  check_fields(request, ProofCheckRequest::fields());
  if (request.certificate.empty()) throw InputError("certificate", "give the certificate file");
  std::ifstream in(request.certificate);
  if (!in) throw InputError("certificate", "cannot read " + request.certificate);
  nlohmann::json cert;
  try {
    in >> cert;
  } catch (const nlohmann::json::exception&) {
    throw InputError("certificate", request.certificate + " is not JSON");
  }
  if (!cert.is_object() || cert.value("format", "") != kLimProofFormat)
    throw InputError("certificate", request.certificate + " is not a hopper-lim-proof certificate");
  Parameters params;
  std::shared_ptr<Activation> activation;
  HopperModel model(params, ForceLength::constant, ForceVelocity::constant);
  try {
    const nlohmann::json& sys = cert.at("system");
    for (const auto& [name, value] : Parameters::assignments(sys.at("parameters")))
      params.set(name, value);
    model = HopperModel(params, parse_force_length(sys.at("fl").get<std::string>()),
                        parse_force_velocity(sys.at("fv").get<std::string>()));
    activation = activation_from_json(cert.at("activation"), model);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("certificate", request.certificate + ": " + e.what());
  }
  ProofCheckRun run;
  run.check = check_lim_proof_certificate(cert, model, *activation);
  run.report = {{"certificate", request.certificate}, {"accepted", run.check.accepted},
                {"reason", run.check.reason},         {"boxes", run.check.boxes},
                {"seconds", run.check.seconds},       {"r_proof", cert.value("r_proof", 0.0)},
                {"y_star", cert.value("y_star", 0.0)}};
  return run;
}

}  // namespace hopper
