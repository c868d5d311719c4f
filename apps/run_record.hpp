#pragma once
// Recording and replaying a run. `--config FILE` (CLI11's TOML reader, config_file.hpp) sets
// any option; `--write-config` prints the effective configuration and exits; `--run-dir DIR`
// writes DIR/config.toml (that configuration), DIR/command.json (argv, folder, times, exit
// status, version) and copies of stdout and stderr, so `hopper --config DIR/config.toml <command>`
// repeats the run. Every JSON document printed on stdout carries the same provenance: version,
// commit, the command as a canonical line and the effective value of every option -- built
// from the configuration, not from argv, so a run and its replay print the same document.
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace hopper::cli {

/// The top-level options: --config, --write-config, --run-dir (values kept here).
struct RunOptions {
  bool write_config = false;
  std::string run_dir;
  void add_to(CLI::App& app);
};
RunOptions& run_options();

/// Remembers the parsed application and the subcommand that runs (for provenance).
void set_current_command(const CLI::App* app, const CLI::App* sub);

/// The effective configuration as TOML: the global flags, then `[<command>]` with every
/// option of the command -- given or default; an option with neither is a comment line.
std::string effective_config();

/// Provenance of a stdout JSON document: tool, version, commit, "command" (the canonical
/// command line: the options whose value differs from their default), "options" (every
/// option's effective value) and the time of writing.
nlohmann::json run_provenance();

/// A started --run-dir record in a claimed folder (record_folder.hpp): writes config.toml and
/// command.json now, tees stdout and stderr into the folder until finish(status). Throws
/// InputError for an unusable folder, and then leaves nothing in it.
class RunRecord {
 public:
  RunRecord(const std::string& dir, int argc, char** argv);
  ~RunRecord();
  RunRecord(const RunRecord&) = delete;
  RunRecord& operator=(const RunRecord&) = delete;
  /// Stops the copies and completes command.json with the exit status; returns it, or 1 with
  /// one error line when a successful run could not be recorded or shown in full.
  int finish(int status);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hopper::cli
