#pragma once
// A controller ready to analyse: the system it runs on, its activation profile and the
// height where the search for its periodic orbit starts. Built either by designing the
// symmetric a_S for a system or from a saved profile (JSON with its system, or a CSV table
// t_s,a that runs on the system it is given). This is what every command, the Python module
// and the experiments start from, so they all analyse the same thing.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/activation/profile_io.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/hopper_model.hpp"

namespace hopper {

/// Changes to a system named by the user: each set field replaces the base's.
struct SystemOverrides {
  std::optional<ForceLength> fl;
  std::optional<ForceVelocity> fv;
  /// Parameter overrides applied in order (a config file's values first, then name=value).
  std::vector<std::pair<std::string, double>> parameters;

  bool empty() const { return !fl && !fv && parameters.empty(); }
  /// What a front end should tell the user about these overrides (as data: the CLI logs each,
  /// Python raises a UserWarning): setting w, which has no effect.
  std::vector<std::string> warnings() const;
  /// `base` with the overrides applied and validated; throws InputError.
  SystemSpec apply(SystemSpec base) const;
};

/// The parameter overrides of a config file: a JSON object {"Fmax": 2000, ...}, or such an
/// object under the key "parameters". Throws InputError naming the file.
std::vector<std::pair<std::string, double>> read_parameter_config(const std::string& path);

/// Start height of the periodic-orbit search when nothing better is known [m]: l0 + 0.08,
/// inside the basin of every stable orbit of the paper's controllers (their apexes lie at
/// l0 + 0.01 ... l0 + 0.12).
double default_start_height(const Parameters& p);

/// Where `returnmap` (and a sweep's search for every fixed point) scans the apex map by
/// default [m]: from just above the touch-down height, l0 + 1e-4, to 0.15 m above the
/// controller's start height — wide enough for the unstable orbits below the stable ones
/// and for the stable ones of perturbed parameters.
std::pair<double, double> default_return_map_range(const Parameters& p, double start_height);

struct Controller {
  SystemSpec system;
  std::shared_ptr<const HopperModel> model;
  std::shared_ptr<const Activation> activation;
  std::string label;          ///< "symmetric constant-linear", or the file name
  double start_height = 0;    ///< where the periodic-orbit search starts [m]
  nlohmann::json design;      ///< kappa, y0, a_max of an a_S designed here
  nlohmann::json provenance;  ///< the file's provenance block, if loaded from a file
};

/// Designs a_S for `system` (κ by bracketing, y0 maximising P_H unless fixed).
/// Throws ComputationError when no admissible design exists.
Controller symmetric_controller(const SystemSpec& system, std::optional<double> y0 = {});

/// How a profile file that stores a recipe rather than a table (a_S: kappa and y0) is read
/// on a system other than its own.
enum class ProfileReading {
  /// The signal a(t_a) is frozen: a_S is built on the system recorded in the file (where it
  /// was designed) and then runs unchanged on the overridden system.
  frozen,
  /// a_S is rebuilt from the stored kappa and y0 on the overridden system (its reference
  /// orbit changes with the parameters, which keeps y* at y0).
  redesign
};

/// True when both name the same f_l, f_v and every Table 1 value (bit for bit).
bool same_system(const SystemSpec& a, const SystemSpec& b);

/// The start apex height a front end was given for a controller on a system with rest length
/// `l0`: it must lie in (l0, l0 + kMaxApexRise] m. Throws InputError ("the start apex height
/// y0 must lie in ...").
void check_start_height(double y0, double l0);

/// A profile held in memory, as a front end has it after loading or building one.
struct ProfileValue {
  std::shared_ptr<const Activation> activation;  ///< built on `system` (a table: on any)
  nlohmann::json activation_json;      ///< activation->to_json(): a recipe (a_S) is rebuilt from it
  std::optional<SystemSpec> system;    ///< the system it was made for, if known (not for a CSV)
  std::optional<double> start_height;  ///< its recorded orbit height [m], if known
  std::string label;                   ///< a file name, "symmetric hill-hill", ...
  nlohmann::json design;               ///< kappa, y0, a_max of an a_S designed for `system`
  nlohmann::json provenance;           ///< the file's provenance block, if loaded from a file
};

/// A profile file as a ProfileValue: JSON on its recorded system (its orbit height and
/// provenance kept), CSV without a system. Throws InputError naming the file.
ProfileValue load_profile_value(const std::string& path);

/// What a front end asks to analyse, and the one rule that turns it into a controller (the
/// CLI's --activation/--fl/--fv/--param/--y0/--redesign and Python's profile/system/y0 mean
/// the same through it):
/// - no profile: the a_S of `system`, designed with its apex fixed at y0 if given;
/// - a profile: on `system` if given, else on its own (a profile without one needs a system);
///   on another system its signal is frozen, or with ProfileReading::redesign a recipe (a_S)
///   is rebuilt there; the orbit search starts at y0, else at the recorded orbit height,
///   else at default_start_height; y0 must lie in (l0, l0 + kMaxApexRise].
struct ControllerRequest {
  std::optional<ProfileValue> profile;
  std::optional<SystemSpec> system;
  std::optional<double> y0;  ///< [m]
  ProfileReading reading = ProfileReading::frozen;

  /// Throws InputError (a request that cannot be met) or ComputationError (no a_S design).
  Controller resolve() const;
};

/// The request of a profile file: JSON on the system recorded in it with `overrides`
/// applied, CSV on `csv_system` with them. Throws InputError naming the file.
ControllerRequest file_request(const std::string& path, const SystemOverrides& overrides,
                               const SystemSpec& csv_system, std::optional<double> y0 = {},
                               ProfileReading reading = ProfileReading::frozen);

/// file_request(...).resolve(): loads a profile file: JSON (the system recorded in it, with
/// `overrides` applied) or CSV (t_s,a rows, run on `csv_system`). The search starts at `y0` if
/// given, else at the orbit recorded in the file, else at default_start_height. `reading` matters
/// only for a symmetric profile with overrides. Throws InputError.
Controller controller_from_file(const std::string& path, const SystemOverrides& overrides,
                                const SystemSpec& csv_system, std::optional<double> y0 = {},
                                ProfileReading reading = ProfileReading::frozen);

}  // namespace hopper
