#include "hopper/activation/profile_io.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "hopper/activation/bump_profile.hpp"
#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/stimulation_profile.hpp"
#include "hopper/activation/symmetric_activation.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/version.hpp"

namespace hopper {

nlohmann::json to_json(const SystemSpec& s) {
  return {{"fl", to_string(s.fl)}, {"fv", to_string(s.fv)}, {"parameters", s.parameters.to_json()}};
}

SystemSpec system_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("\"system\" must be an object");
  SystemSpec s;
  if (!j.contains("fl") || !j["fl"].is_string() || !j.contains("fv") || !j["fv"].is_string()) {
    throw InputError("\"system\" needs string fields \"fl\" and \"fv\"");
  }
  s.fl = parse_force_length(j["fl"].get<std::string>());
  s.fv = parse_force_velocity(j["fv"].get<std::string>());
  if (j.contains("parameters")) s.parameters.apply_json(j["parameters"]);
  s.parameters.validate();
  return s;
}

nlohmann::json provenance(const nlohmann::json& extra) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  nlohmann::json p = {
      {"tool", "hopper"}, {"version", kVersion}, {"commit", kGitCommit}, {"written_utc", buf}};
  if (extra.is_object()) p.update(extra);
  return p;
}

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
double number_field(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) {
    throw InputError(std::string("activation field \"") + key + "\" is missing or not a number");
  }
  return j[key].get<double>();
}
Extension extension_field(const nlohmann::json& j) {
  if (!j.contains("extension")) return Extension::hold;
  if (!j["extension"].is_string())
    throw InputError("activation field \"extension\" must be a string");
  return parse_extension(j["extension"].get<std::string>());
}
}  // namespace

std::shared_ptr<Activation> activation_from_json(const nlohmann::json& a,
                                                 const HopperModel& model) {
  if (!a.is_object() || !a.contains("kind") || !a["kind"].is_string()) {
    throw InputError("\"activation\" must be an object with a string \"kind\"");
  }
  const std::string kind = a["kind"].get<std::string>();
  if (kind == "symmetric") {
    const double kappa = number_field(a, "kappa");
    const double y0 = number_field(a, "y0_m");
    const int n = a.contains("half_intervals") && a["half_intervals"].is_number_integer()
                      ? a["half_intervals"].get<int>()
                      : 256;
    if (!(kappa >= 1.0) || !(y0 > model.params().l0)) {
      throw InputError("symmetric activation needs kappa >= 1 and y0_m > l0");
    }
    try {
      return std::make_shared<SymmetricActivation>(model, y0, kappa, n, extension_field(a));
    } catch (const ComputationError& e) {
      throw InputError(std::string("symmetric activation cannot be rebuilt: ") + e.what());
    }
  }
  if (kind == "constant") {
    return std::make_shared<ConstantActivation>(number_field(a, "a"));
  }
  if (kind == "nodal") return NodalProfile::from_json(a);
  if (kind == "tabulated") return TabulatedProfile::from_json(a);
  if (kind == "stimulation") return StimulationProfile::from_json(a);
  if (kind == "bump") return BumpProfile::from_json(a);
  throw InputError("unknown activation kind '" + kind + "'");
}

LoadedProfile read_profile_file(const std::string& path) {
  LoadedProfile out;
  out.document = read_json_file(path, "profile file");
  const auto& d = out.document;
  try {
    if (!d.is_object() || d.value("format", "") != "hopper-profile") {
      throw InputError("not a hopper profile (\"format\": \"hopper-profile\" missing)");
    }
    if (!d.contains("system")) throw InputError("\"system\" missing");
    if (!d.contains("activation")) throw InputError("\"activation\" missing");
    out.system = system_from_json(d["system"]);
  } catch (const InputError& e) {
    throw InputError("profile file '" + path + "': " + e.what());
  }
  return out;
}

void write_json_file(const std::string& path, const nlohmann::json& doc) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError("cannot write '" + path + "' (is the folder there and writable?)");
    out << doc.dump(2) << "\n";
    if (!out) throw InputError("writing '" + path + "' failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError("cannot move the finished file to '" + path + "'");
  }
}

}  // namespace hopper
