#include "run_record.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/provenance.hpp"
#include "hopper/version.hpp"
#include "output_files.hpp"

namespace hopper::cli {
namespace {

const CLI::App* g_app = nullptr;
const CLI::App* g_sub = nullptr;

/// Options that describe the run itself, not the computation: never in a configuration.
bool is_run_option(const CLI::Option& opt) {
  const std::string n = opt.get_single_name();
  return !opt.get_configurable() || n == "help" || n == "help-all" || n == "version";
}

/// The value an option has when not given, in TOML syntax; empty when it has no printable
/// default.
std::string default_value(const CLI::Option& opt) {
  if (!opt.get_default_str().empty())
    return CLI::detail::convert_arg_for_ini(opt.get_default_str());
  if (opt.get_expected_min() == 0) return "false";  // a flag not given
  return "";
}

/// The effective value of an option in the same syntax: given, else its default.
std::string effective_value(const CLI::Option& opt) {
  return opt.count() > 0 ? CLI::detail::ini_join(opt.reduced_results()) : default_value(opt);
}

void write_section(std::ostream& out, const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options({})) {
    if (is_run_option(*opt)) continue;
    const std::string value = effective_value(*opt);
    if (value.empty())
      out << "# " << opt->get_single_name() << "=  (not set; no default)\n";
    else
      out << opt->get_single_name() << "=" << value << "\n";
  }
}

/// Every option of `app` with its effective value, as strings (TOML syntax).
void collect_options(const CLI::App& app, nlohmann::json& into) {
  for (const CLI::Option* opt : app.get_options({})) {
    if (is_run_option(*opt)) continue;
    const std::string value = effective_value(*opt);
    if (!value.empty()) into[opt->get_single_name()] = value;
  }
}

/// `word` as one shell word: unchanged when it needs no quoting, else in single quotes.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789-_.,:=/+@%") == std::string::npos;
  if (plain) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The options of `app` whose value differs from their default, as command-line words.
void changed_options(const CLI::App& app, std::string& line) {
  for (const CLI::Option* opt : app.get_options({})) {
    if (is_run_option(*opt) || opt->count() == 0) continue;
    const std::string value = effective_value(*opt);
    if (value == default_value(*opt)) continue;
    const std::string name = opt->get_single_name();
    line += (name.size() == 1 ? " -" : " --") + name;
    if (opt->get_expected_min() == 0) continue;  // a flag: its name says it
    for (const std::string& v : opt->reduced_results()) line += " " + shell_word(v);
  }
}

/// CLI11's TOML reader, refusing a JSON file with a pointer to the option that reads one (the
/// TOML reader would take `{"Fmax": 2000}` for an odd option name).
class TomlConfig : public CLI::ConfigTOML {
 public:
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::ws(input);
    if (input.peek() == '{')
      throw CLI::ConfigError(
          "--config reads TOML/INI (as --write-config prints); a JSON file of Table 1 "
          "parameters goes to the command's --params");
    return CLI::ConfigTOML::from_config(input);
  }
};

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

/// Copies what is written to file descriptor `fd` (1 or 2) into `path` as well: the
/// descriptor is pointed at a pipe whose reader writes to the original and to the file.
class DescriptorTee {
 public:
  DescriptorTee(int fd, const std::string& path) : fd_(fd) {
    file_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    int p[2];
    if (file_ < 0 || ::pipe(p) != 0)
      throw InputError("--run-dir: cannot write " + quote_input(path) + ": " +
                       std::strerror(errno));
    original_ = ::dup(fd_);
    ::dup2(p[1], fd_);
    ::close(p[1]);
    reader_ = std::thread([this, in = p[0]] {
      char buf[4096];
      for (ssize_t n; (n = ::read(in, buf, sizeof buf)) != 0;) {
        if (n < 0) {
          if (errno == EINTR) continue;
          break;
        }
        write_all(original_, buf, static_cast<std::size_t>(n));
        write_all(file_, buf, static_cast<std::size_t>(n));
      }
      ::close(in);
    });
  }
  ~DescriptorTee() { stop(); }
  DescriptorTee(const DescriptorTee&) = delete;
  DescriptorTee& operator=(const DescriptorTee&) = delete;

  /// Restores the descriptor; the reader ends at the pipe's end of file.
  void stop() {
    if (!reader_.joinable()) return;
    std::fflush(fd_ == 1 ? stdout : stderr);
    ::dup2(original_, fd_);  // closes the pipe's last writer
    reader_.join();
    ::close(original_);
    ::close(file_);
  }

 private:
  static void write_all(int fd, const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return;
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  int fd_, file_ = -1, original_ = -1;
  std::thread reader_;
};

}  // namespace

void RunOptions::add_to(CLI::App& app) {
  app.config_formatter(std::make_shared<TomlConfig>());
  // A name the command does not have is a mistake (a typo, another command's option), not
  // something to skip: CLI11 ignores such lines unless told otherwise.
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_config("--config", "",
                 "read options from a TOML/INI file: `[<command>]` then name=value lines, as "
                 "--write-config prints and --run-dir writes; the command line wins")
      ->configurable(false);
  app.add_flag("--write-config", write_config,
               "print the effective configuration of the command (TOML) and exit")
      ->configurable(false);
  app.add_option("--run-dir", run_dir,
                 "record the run in this new folder: config.toml, command.json, stdout, stderr")
      ->configurable(false);
}

RunOptions& run_options() {
  static RunOptions options;
  return options;
}

void set_current_command(const CLI::App* app, const CLI::App* sub) {
  g_app = app;
  g_sub = sub;
}

std::string effective_config() {
  std::ostringstream out;
  out << "# hopper " << kVersion << " (" << kGitCommit << "): the effective options of one run\n";
  if (g_app) write_section(out, *g_app);
  if (g_sub) {
    out << "\n[" << g_sub->get_name() << "]\n";
    write_section(out, *g_sub);
  }
  return out.str();
}

nlohmann::json run_provenance() {
  std::string line = "hopper";
  nlohmann::json options = nlohmann::json::object();
  if (g_app) {
    changed_options(*g_app, line);
    collect_options(*g_app, options);
  }
  if (g_sub) {
    line += " " + g_sub->get_name();
    changed_options(*g_sub, line);
    nlohmann::json own = nlohmann::json::object();
    collect_options(*g_sub, own);
    options[g_sub->get_name()] = own;
  }
  return provenance({{"command", line}, {"options", options}});
}

struct RunRecord::Impl {
  std::string dir;
  nlohmann::json command;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::unique_ptr<DescriptorTee> out, err;
  bool finished = false;
};

RunRecord::RunRecord(const std::string& dir, int argc, char** argv) : impl_(new Impl) {
  impl_->dir = dir;
  std::error_code ec;
  if (std::filesystem::exists(dir + "/command.json", ec))
    throw InputError("--run-dir: " + quote_input(dir) +
                     " already holds a recorded run (command.json); choose a new folder");
  ensure_output_folder("--run-dir", dir);
  write_text_file(dir + "/config.toml", effective_config());
  std::vector<std::string> args(argv, argv + argc);
  impl_->command = {{"argv", args},
                    {"cwd", std::filesystem::current_path(ec).string()},
                    {"started_utc", utc_now()},
                    {"provenance", run_provenance()},
                    {"replay", "hopper --config " + dir + "/config.toml " +
                                   (g_sub ? g_sub->get_name() : std::string())}};
  write_text_file(dir + "/command.json", impl_->command.dump(2) + "\n");
  impl_->out = std::make_unique<DescriptorTee>(1, dir + "/stdout.txt");
  impl_->err = std::make_unique<DescriptorTee>(2, dir + "/stderr.txt");
}

void RunRecord::finish(int status) {
  if (impl_->finished) return;
  impl_->finished = true;
  impl_->out->stop();
  impl_->err->stop();
  impl_->command["exit_status"] = status;
  impl_->command["finished_utc"] = utc_now();
  impl_->command["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->t0).count();
  try {
    write_text_file(impl_->dir + "/command.json", impl_->command.dump(2) + "\n");
  } catch (const std::exception&) {
    // The run's own outputs are complete; a record that cannot be completed is not an error.
  }
}

RunRecord::~RunRecord() {
  if (!impl_->finished) finish(-1);
}

}  // namespace hopper::cli
