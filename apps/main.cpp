// `hopper <command> [options]`: dynamics and control of muscle-driven vertical hopping.
// Every subcommand lives in its own apps/cmd_*.cpp and registers itself (cli_common.hpp).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "config_file.hpp"
#include "distribution.hpp"
#include "flag_suggestion.hpp"
#include "help_formatter.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/scheduler.hpp"
#include "hopper/version.hpp"
#include "output_files.hpp"
#include "run_record.hpp"
#include "search_commands.hpp"
#include "stop_signals.hpp"

namespace {

#ifdef HOPPER_DELEGATE_SEARCH
/// The command word of argv: the first argument that is neither a global flag nor the value
/// of a global option (--config FILE, --run-dir DIR).
const char* command_word(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--config") == 0 || std::strcmp(argv[i], "--run-dir") == 0) {
      ++i;
      continue;
    }
    if (argv[i][0] != '-') return argv[i];
  }
  return nullptr;
}

/// For a search command, replaces this process by `hopper-search` beside /proc/self/exe with
/// the same arguments; returns only when that fails.
int delegate_to_search(char** argv) {
  std::string self(4096, '\0');
  const ssize_t n = readlink("/proc/self/exe", self.data(), self.size() - 1);
  if (n <= 0) {
    std::cerr << "[error] cannot locate the hopper executable: " << std::strerror(errno) << "\n";
    return 1;
  }
  self.resize(static_cast<std::size_t>(n));
  const std::string target = self.substr(0, self.rfind('/') + 1) + "hopper-search";
  execv(target.c_str(), argv);
  std::cerr << "[error] cannot run " << target << ": " << std::strerror(errno) << "\n";
  return 1;
}
#endif

}  // namespace

/// Runs the parsed command; every failure is exactly one line on stderr (also under -q and
/// --json), mapped to the exit status: InputError 2, ComputationError 1, a stop signal 128+n.
static int run_command(const std::vector<std::pair<CLI::App*, hopper::cli::Runner>>& runners) {
  using namespace hopper;
  try {
    for (auto& [sub, run] : runners) {
      if (!sub->parsed()) continue;
      if (launched_by_mpi_launcher() && !cli::runs_distributed(sub->get_name()))
        throw InputError(sub->get_name() +
                         " does not run on several MPI ranks (only sweep and basin do): run it "
                         "without mpirun/srun, or with one rank");
      const int status = run();
      if (status == 0 && cli::stop_signal() != 0) {
        spdlog::error("{} arrived after the computation; its outputs are complete",
                      cli::stop_signal_name());
        return 128 + cli::stop_signal();
      }
      return status;
    }
  } catch (const InputError& e) {
    spdlog::error("{}", one_line(cli::input_error_text(e)));
    return 2;
  } catch (const ComputationError& e) {
    spdlog::error("{}", one_line(e.what()));
    return 1;
  } catch (const cli::Interrupted& e) {
    spdlog::error("{} ({}); unfinished outputs were not written", one_line(e.what()),
                  cli::stop_signal_name());
    return 128 + (cli::stop_signal() != 0 ? cli::stop_signal() : 2);
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", one_line(e.what()));
    return 1;
  }
  return 2;
}

int main(int argc, char** argv) {
  using namespace hopper;
#ifdef HOPPER_DELEGATE_SEARCH
  // Ranks of an MPI run need the MPI scheduler, which only hopper-search links.
  if (launched_by_mpi_launcher()) return delegate_to_search(argv);
  if (const char* word = command_word(argc, argv))
    for (const auto& c : cli::kSearchCommands)
      if (std::strcmp(word, c.name) == 0) return delegate_to_search(argv);
#endif
  auto logger = spdlog::stderr_color_mt("hopper");
  logger->set_pattern("[%l] %v");
  spdlog::set_default_logger(logger);
  cli::install_stop_handlers();
  // Under an MPI launcher every rank parses the same command line and learns the same verdict
  // (sweep and basin agree on it before any work): rank 0 alone prints, so a failure is one
  // line, not one per rank.
  const bool silent_rank = launched_by_mpi_launcher() && launcher_rank() > 0;
  auto error_stream = [silent_rank]() -> std::ostream& {
    static std::ostream null_stream(nullptr);
    return silent_rank ? null_stream : std::cerr;
  };

  CLI::App app{
      "hopper: dynamics, control and comparison of muscle-driven vertical hopping\n"
      "(Patko & Zelei 2024 model; see README.md). Every command has --help."};
  app.formatter(std::make_shared<cli::WrappingFormatter>());  // subcommands inherit it
  app.set_version_flag("--version", std::string(kVersion) + " (" + kGitCommit + ")");
  app.require_subcommand(1, 1);
  auto& flags = cli::global_flags();
  app.add_flag("--json", flags.json, "print exactly one JSON object on stdout");
  app.add_flag("-v,--verbose", flags.verbose, "debug logging on stderr");
  app.add_flag("-q,--quiet", flags.quiet, "only errors on stderr");
  cli::run_options().add_to(app);

  std::vector<std::pair<CLI::App*, cli::Runner>> runners;
  for (auto& spec : cli::command_registry()) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    sub->fallthrough();  // global flags may follow the subcommand
    if (!spec.footer.empty()) sub->footer("\n" + spec.footer);
    runners.emplace_back(sub, spec.setup(*sub));
  }
#ifdef HOPPER_DELEGATE_SEARCH
  // Listed in --help; never parsed here (main delegated them above).
  for (const auto& c : cli::kSearchCommands) app.add_subcommand(c.name, c.description);
#endif
  // A mistyped command deserves its own message (CLI11 would only say one is required).
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const auto& spec : cli::command_registry()) {
      known = known || spec.name == argv[1];
      names += " " + spec.name;
    }
#ifdef HOPPER_DELEGATE_SEARCH
    for (const auto& c : cli::kSearchCommands) names += std::string(" ") + c.name;
#endif
    if (!known) {
      error_stream() << "[error] unknown command " << quote_input(argv[1]) << " (commands:" << names
                     << "; see hopper --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line (CLI11's own exit() adds a second): the problem and where to read more.
    std::string where = "hopper";
    for (const CLI::App* sub : app.get_subcommands()) where += " " + sub->get_name();
    const std::string hint =
        cli::flag_suggestion(app, std::vector<std::string>(argv + 1, argv + argc));
    error_stream() << "[error] " << one_line(cli::config_error_text(e.what())) << hint << " (see "
                   << where << " --help)\n";
    return 2;
  }
  spdlog::set_level(flags.quiet     ? spdlog::level::err
                    : flags.verbose ? spdlog::level::debug
                                    : spdlog::level::info);
  if (silent_rank) spdlog::set_level(spdlog::level::off);
  CLI::App* command = nullptr;
  for (auto& [sub, run] : runners)
    if (sub->parsed()) command = sub;
  cli::set_current_command(&app, command);
  if (cli::run_options().write_config) {
    std::cout << cli::effective_config();
    return cli::flush_stdout(0);
  }
  std::unique_ptr<cli::RunRecord> record;
  if (!cli::run_options().run_dir.empty() && !silent_rank) {
    try {
      record = std::make_unique<cli::RunRecord>(cli::run_options().run_dir, argc, argv);
    } catch (const std::exception& e) {
      spdlog::error("{}", one_line(e.what()));
      return 2;
    }
  }
  int status = cli::flush_stdout(run_command(runners));
  if (record) status = record->finish(status);
  return status;
}
