#pragma once
// Saving and loading controllers (activation profiles) as JSON, with their provenance:
// the system they were made for (f_l, f_v, Table 1 parameters), the tool version and any
// extra fields the producer adds (seed, budget, objective, ...).
//
// File layout (format "hopper-profile", version 1):
//   { "format": "hopper-profile", "format_version": 1,
//     "system": {"fl": "...", "fv": "...", "parameters": {...}},
//     "activation": { "kind": "symmetric" | ..., kind-specific fields },
//     "provenance": { "tool": "hopper", "version": "...", "commit": "...", ... } }
// Field ranges checked on reading (they bound the work and memory a file can ask for):
//   symmetric: kappa in [1, 100], y0_m in (l0, l0 + 100 m], half_intervals integer in
//   [4, 65536] (default 256); constant: a in [0, 1]; nodal: 2..1000 nodes in [0, 1],
//   window_s in [0.001, 100] s; tabulated: 2..10^6 points >= 1e-9 s apart. Files: JSON of at most
//   256 MB, nested at most 64 levels (json_file.hpp). Errors name the file and the field
//   ("profile file 'x.json': activation.kappa must be a number in [1, 100] (got 1e+308)").
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "hopper/common/provenance.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/system_spec.hpp"

namespace hopper {

constexpr double kSymmetricKappaMin = 1.0, kSymmetricKappaMax = 100.0;
constexpr int kSymmetricMaxHalfIntervals = 65536;
/// Apex heights (profiles, --y0, start states) lie at most this far above l0 [m].
constexpr double kMaxApexRise = 100.0;

/// The document written for a profile (activation + system + provenance).
nlohmann::json profile_document(const Activation& activation, const SystemSpec& system,
                                const nlohmann::json& provenance_extra = nlohmann::json::object());

/// Writes profile_document(activation, system, provenance_extra) to `path` atomically, with
/// `orbit` (the measures of its periodic orbit, if known) under the key "orbit".
void save_profile(const std::string& path, const Activation& activation, const SystemSpec& system,
                  const nlohmann::json& provenance_extra = nlohmann::json::object(),
                  const nlohmann::json& orbit = nlohmann::json());

/// Rebuilds an activation from its "activation" object; `model` is the system it is used
/// with (a_S is regenerated from kappa and y0 on that system). Throws InputError.
std::shared_ptr<Activation> activation_from_json(const nlohmann::json& activation,
                                                 const HopperModel& model);

struct LoadedProfile {
  SystemSpec system;        ///< the system recorded in the file
  nlohmann::json document;  ///< the whole file
};

/// Reads and checks a profile file (throws InputError naming the file and the problem).
LoadedProfile read_profile_file(const std::string& path);
/// The checks of read_profile_file on a parsed document; `path` names it in messages.
LoadedProfile profile_from_document(nlohmann::json document, const std::string& path);

/// Writes JSON atomically (temporary file + rename); throws InputError if not writable.
void write_json_file(const std::string& path, const nlohmann::json& doc);

}  // namespace hopper
