#pragma once
// Shared pieces of the `hopper` command line: the subcommand registry, global flags, the
// options that name a system (--fl --fv --param --config) and a controller (--activation or
// a symmetric a_S designed on the fly), and output helpers. No physics here (STYLE.md 9).
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopper/activation/profile_io.hpp"
#include "hopper/analysis/orbit_measures.hpp"

namespace hopper::cli {

struct GlobalFlags {
  bool json = false;     ///< print exactly one JSON object on stdout
  bool verbose = false;  ///< debug logs on stderr
  bool quiet = false;    ///< errors only on stderr
};
GlobalFlags& global_flags();

/// A subcommand registers itself from its own file with a static CommandRegistrar:
/// `setup` adds the options to the CLI11 subcommand and returns the function that runs it
/// (returning the exit status). Exceptions are mapped by main(): InputError -> 2,
/// ComputationError -> 1.
using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& sub)>;
struct CommandSpec {
  std::string name, description;
  Setup setup;
};
std::vector<CommandSpec>& command_registry();
struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, Setup setup);
};

/// --fl, --fv, --param name=value (repeatable), --config FILE.
struct SystemOptions {
  std::string fl = "constant", fv = "linear", config;
  std::vector<std::string> params;
  CLI::Option *fl_opt = nullptr, *fv_opt = nullptr;
  void add_to(CLI::App& app);
  /// True if the user named the system explicitly (overriding a profile's own system).
  bool given() const;
  /// The system: `base` (e.g. from a profile file) or the defaults, with the options applied.
  SystemSpec resolve(const SystemSpec* base = nullptr) const;
};

/// --activation FILE and --y0 H.
struct ControllerOptions {
  std::string activation_file;
  std::optional<double> y0;
  void add_to(CLI::App& app, const std::string& y0_help);
};

/// A controller ready to analyse.
struct Controller {
  SystemSpec system;
  std::shared_ptr<HopperModel> model;
  std::shared_ptr<Activation> activation;
  std::string label;        ///< e.g. "symmetric constant-linear" or the file name
  double start_height = 0;  ///< where the periodic-orbit search starts [m]
  nlohmann::json design;    ///< kappa, y0 for a_S designed on the fly
};

/// Loads --activation FILE (its system, unless --fl/--fv/--param override it; a .csv file
/// of t_s,a rows runs on the named system from --y0 or l0 + 0.08 m) or designs a_S
/// for the named system (with --y0 fixing its apex height). Throws InputError /
/// ComputationError.
Controller resolve_controller(const SystemOptions& sys, const ControllerOptions& ctl);

/// The six systems of the paper, f_v-major as in Table 2: (fl, fv) pairs.
std::vector<std::pair<ForceLength, ForceVelocity>> paper_systems();

void print_json(const nlohmann::json& j);

/// LIM1-3 (Table 3 settings, the given seed) of the stable fixed point y_star, as
/// {"LIM1": .., "LIM2": .., "LIM3": ..}; used by `--lim` of symmetric and analyze.
nlohmann::json lim_measures(const HopperModel& model, const Activation& activation, double y_star,
                            std::uint64_t seed);

}  // namespace hopper::cli
