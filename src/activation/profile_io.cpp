#include "hopper/activation/profile_io.hpp"

#include "hopper/activation/bump_profile.hpp"
#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/stimulation_profile.hpp"
#include "hopper/activation/symmetric_activation.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

nlohmann::json profile_document(const Activation& activation, const SystemSpec& system,
                                const nlohmann::json& provenance_extra) {
  return {{"format", "hopper-profile"},
          {"format_version", 1},
          {"system", to_json(system)},
          {"activation", activation.to_json()},
          {"provenance", provenance(provenance_extra)}};
}

void save_profile(const std::string& path, const Activation& activation, const SystemSpec& system,
                  const nlohmann::json& provenance_extra, const nlohmann::json& orbit) {
  nlohmann::json doc = profile_document(activation, system, provenance_extra);
  if (!orbit.is_null()) doc["orbit"] = orbit;
  write_json_file(path, doc);
}

namespace {
Extension extension_field(const nlohmann::json& a) {
  return parse_extension(json_string_or(a, "activation", "extension", "hold"));
}
}  // namespace

std::shared_ptr<Activation> activation_from_json(const nlohmann::json& a,
                                                 const HopperModel& model) {
  if (!a.is_object())
    throw InputError("activation must be an object (got " + describe_json(a) + ")");
  const std::string kind = json_string_or(a, "activation", "kind", "");
  if (kind == "symmetric") {
    // Ranges (documented in profile_io.hpp) bound the work and memory a file can ask for.
    const double l0 = model.params().l0;
    const double kappa =
        json_number(a, "activation", "kappa", kSymmetricKappaMin, kSymmetricKappaMax);
    const double y0 = json_number(a, "activation", "y0_m", l0, l0 + kMaxApexRise);
    if (!(y0 > l0)) throw InputError("activation.y0_m must exceed l0 = " + short_number(l0) + " m");
    const int n = static_cast<int>(
        json_integer_or(a, "activation", "half_intervals", 4, kSymmetricMaxHalfIntervals, 256));
    std::shared_ptr<SymmetricActivation> s;
    try {
      s = std::make_shared<SymmetricActivation>(model, y0, kappa, n, extension_field(a));
    } catch (const ComputationError& e) {
      throw InputError(std::string("symmetric activation cannot be rebuilt: ") + e.what());
    }
    // A kappa below the design's minimum gives a_S > 1, which no muscle can produce (found
    // by fuzzing: such files were analysed silently).
    if (!(s->max_value() <= 1 + 1e-9))
      throw InputError("activation.kappa = " + short_number(kappa) +
                       " is too small for y0_m = " + short_number(y0) +
                       " m on this system: max a_S = " + short_number(s->max_value()) + " > 1");
    return s;
  }
  if (kind == "constant") {
    return std::make_shared<ConstantActivation>(json_number(a, "activation", "a", 0.0, 1.0));
  }
  if (kind == "nodal") return NodalProfile::from_json(a);
  if (kind == "tabulated") return TabulatedProfile::from_json(a);
  if (kind == "stimulation") return StimulationProfile::from_json(a);
  if (kind == "bump") return BumpProfile::from_json(a);
  throw InputError("unknown activation kind " + quote_input(kind) +
                   " (expected symmetric, constant, nodal, tabulated, stimulation or bump)");
}

LoadedProfile read_profile_file(const std::string& path) {
  return profile_from_document(read_json_file(path, "profile file"), path);
}

LoadedProfile profile_from_document(nlohmann::json document, const std::string& path) {
  LoadedProfile out;
  out.document = std::move(document);
  const auto& d = out.document;
  try {
    if (d.is_object() && d.value("format", nlohmann::json()) == "hopper-controller")
      throw InputError(
          "a feedback controller (\"format\": \"hopper-controller\"), not a profile: only "
          "analyze, continue and returnmap read one so far");
    if (!d.is_object() || !d.contains("format") || d["format"] != "hopper-profile") {
      throw InputError("not a hopper profile (\"format\": \"hopper-profile\" missing)");
    }
    if (!d.contains("system")) throw InputError("\"system\" missing");
    if (!d.contains("activation")) throw InputError("\"activation\" missing");
    out.system = system_from_json(d["system"]);
    // Build the activation once on the file's own system, so that every field is checked
    // here, with the file's name, before a caller starts any work.
    activation_from_json(d["activation"], out.system.model());
  } catch (const InputError& e) {
    throw InputError("profile file " + quote_input(path) + ": " + e.what());
  }
  return out;
}

void write_json_file(const std::string& path, const nlohmann::json& doc) {
  write_file_atomically(path, doc.dump(2) + "\n");
}

}  // namespace hopper
