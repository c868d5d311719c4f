#pragma once
// Shared pieces of the `hopper` command line: the subcommand registry, global flags, the
// options that name a system (--fl --fv --param --params) and a controller (--activation or
// a symmetric a_S designed on the fly), and output helpers. No physics here: the front end only
// turns input into library calls.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopper/common/errors.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/reports.hpp"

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
  std::string footer;  ///< printed under the options by --help
};
std::vector<CommandSpec>& command_registry();
struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, Setup setup);
  /// A command described by its request (experiments/command_doc.hpp): the brief in the
  /// command list, the summary under its options.
  CommandRegistrar(const CommandDoc& doc, Setup setup);
};

/// The options named by a request field of the library ("from/to" -> "--from/--to",
/// "lim_iterations" -> "--lim-iterations").
std::string option_names(const std::string& field);
/// An InputError as the CLI prints it: prefixed with the options of its field, if it names one.
std::string input_error_text(const InputError& e);

/// Runs `f`, prefixing an InputError's message with the option it concerns (library
/// messages do not name CLI flags); returns what `f` returns.
template <class F>
auto with_option(const char* option, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(std::string(option) + ": " + e.what());
  }
}

/// --fl, --fv, --param name=value (repeatable), --params FILE.json.
struct SystemOptions {
  // The library's default system (SystemSpec{}), as Python's hopper.System().
  std::string fl = to_string(SystemSpec{}.fl), fv = to_string(SystemSpec{}.fv), config;
  std::vector<std::string> params;
  CLI::Option *fl_opt = nullptr, *fv_opt = nullptr;
  void add_to(CLI::App& app);
  /// True if the user named the system explicitly (overriding a profile's own system).
  bool given() const;
  /// What the options change (--params values first, then each --param in order).
  SystemOverrides overrides() const;
  /// The named f_l-f_v (default constant-linear) with Table 1 parameters, no overrides.
  SystemSpec base() const;
  /// base() with the overrides applied.
  SystemSpec resolve() const { return overrides().apply(base()); }
};

/// --activation FILE, --redesign and --y0 H.
struct ControllerOptions {
  std::string activation_file;
  bool redesign = false;  ///< a symmetric profile is rebuilt on the system named here
  std::optional<double> y0;
  void add_to(CLI::App& app, const std::string& y0_help);
};

/// The request of --activation FILE with the system options: a JSON profile on its own system
/// with --fl/--fv/--param overriding it (a warning says so), a CSV of t_s,a rows on the named
/// system. Throws InputError naming the file.
ControllerRequest profile_request(const SystemOptions& sys, const std::string& file,
                                  std::optional<double> y0 = std::nullopt, bool redesign = false);

/// Loads --activation FILE (a JSON profile on its own system, with --fl/--fv/--param
/// overriding it; a CSV of t_s,a rows on the named system) or designs a_S for the named
/// system (with --y0 fixing its apex height). Throws InputError / ComputationError.
Controller resolve_controller(const SystemOptions& sys, const ControllerOptions& ctl);

void print_json(const nlohmann::json& j);

/// --wide-lanes (SimulationOptions::wide_lanes) on a command whose returns run in lanes.
void add_wide_lanes_flag(CLI::App& app, bool& wide_lanes);

}  // namespace hopper::cli
