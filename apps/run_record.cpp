#include "run_record.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <thread>
#include <vector>

#include "config_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/provenance.hpp"
#include "hopper/version.hpp"
#include "record_folder.hpp"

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

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

/// Copies what is written to file descriptor `fd` (1 or 2) into the file `file` as well: the
/// descriptor is pointed at a pipe whose reader writes to the original and to the file. A
/// failed write is remembered (and that destination dropped), for finish() to report.
class DescriptorTee {
 public:
  DescriptorTee(int fd, int file, std::string name) : fd_(fd), file_(file), name_(std::move(name)) {
    int p[2];
    if (::pipe2(p, O_CLOEXEC) != 0) {
      const int err = errno;
      ::close(file_);
      throw InputError("--run-dir: cannot copy " + std::string(fd == 1 ? "stdout" : "stderr") +
                       ": " + std::strerror(err));
    }
    original_ = ::fcntl(fd_, F_DUPFD_CLOEXEC, 3);
    ::dup2(p[1], fd_);
    ::close(p[1]);
    reader_ = std::thread([this, in = p[0]] {
      char buf[4096];
      for (ssize_t n; (n = ::read(in, buf, sizeof buf)) != 0;) {
        if (n < 0) {
          if (errno == EINTR) continue;
          break;
        }
        const auto size = static_cast<std::size_t>(n);
        if (original_error_ == 0 && !write_all(original_, buf, size)) original_error_ = errno;
        if (file_error_ == 0 && !write_all(file_, buf, size)) file_error_ = errno;
      }
      ::close(in);
    });
  }
  ~DescriptorTee() { stop(); }
  DescriptorTee(const DescriptorTee&) = delete;
  DescriptorTee& operator=(const DescriptorTee&) = delete;

  /// Restores the descriptor; the reader ends at the pipe's end of file. Returns what could
  /// not be written ("" if everything was).
  std::string stop() {
    if (!reader_.joinable()) return "";
    std::fflush(fd_ == 1 ? stdout : stderr);
    ::dup2(original_, fd_);  // closes the pipe's last writer
    reader_.join();
    ::close(original_);
    if (file_error_ == 0 && ::fsync(file_) != 0 && errno != EINVAL) file_error_ = errno;
    if (::close(file_) != 0 && file_error_ == 0 && errno != EINTR) file_error_ = errno;
    // A stderr that cannot be written has no one to tell.
    if (fd_ == 1 && original_error_ != 0)
      return std::string("cannot write stdout: ") + std::strerror(original_error_);
    if (file_error_ != 0)
      return "--run-dir: cannot write " + quote_input(name_) + ": " + std::strerror(file_error_);
    return "";
  }

 private:
  int fd_, file_, original_ = -1;
  std::string name_;
  int original_error_ = 0, file_error_ = 0;
  std::thread reader_;
};

}  // namespace

void RunOptions::add_to(CLI::App& app) {
  app.config_formatter(std::make_shared<TomlConfig>(&app));
  // A name the command does not have is a mistake (a typo, another command's option), not
  // something to skip: CLI11 ignores such lines unless told otherwise.
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_config("--config", "",
                 "read options from a TOML/INI file: `[<command>]` then name=value lines, as "
                 "--write-config prints and --run-dir writes; the command line wins")
      ->configurable(false)
      ->check(config_file_check());
  app.add_flag("--write-config", write_config,
               "print the effective configuration of the command (TOML) and exit")
      ->configurable(false);
  app.add_option("--run-dir", run_dir,
                 "record the run in this new (or empty) folder: config.toml, command.json, "
                 "stdout, stderr")
      ->configurable(false)
      ->check(CLI::Validator(
          [](std::string& dir) { return dir.empty() ? std::string("must name a folder") : ""; },
          "DIR"));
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
  std::unique_ptr<RecordFolder> folder;
  nlohmann::json command;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::unique_ptr<DescriptorTee> out, err;
  bool finished = false;
};

RunRecord::RunRecord(const std::string& dir, int argc, char** argv) : impl_(new Impl) {
  impl_->folder = std::make_unique<RecordFolder>(dir);
  RecordFolder& folder = *impl_->folder;
  try {
    const std::string config = effective_config();
    const int fd = folder.create("config.toml");
    const bool ok = write_all(fd, config.data(), config.size());
    const int why = errno;
    if (::close(fd) != 0 || !ok)
      throw InputError("--run-dir: cannot write " + quote_input(folder.path("config.toml")) + ": " +
                       std::strerror(ok ? errno : why));
    std::error_code ec;
    std::vector<std::string> args(argv, argv + argc);
    impl_->command = {{"argv", args},
                      {"cwd", std::filesystem::current_path(ec).string()},
                      {"started_utc", utc_now()},
                      {"provenance", run_provenance()},
                      {"replay", "hopper --config " + shell_word(folder.path("config.toml")) +
                                     (g_sub ? " " + g_sub->get_name() : std::string())}};
    folder.replace("command.json", impl_->command.dump(2) + "\n");
    impl_->out =
        std::make_unique<DescriptorTee>(1, folder.create("stdout.txt"), folder.path("stdout.txt"));
    impl_->err =
        std::make_unique<DescriptorTee>(2, folder.create("stderr.txt"), folder.path("stderr.txt"));
  } catch (...) {
    impl_->out.reset();
    impl_->err.reset();
    folder.remove();  // a record that did not start does not block the folder
    impl_->finished = true;
    throw;
  }
}

int RunRecord::finish(int status) {
  if (impl_->finished) return status;
  impl_->finished = true;
  // Each failure is reported only when the run had none: one line in all.
  auto failed = [&status](const std::string& why) {
    if (why.empty() || status != 0) return;
    spdlog::error("{}", one_line(why));
    status = 1;
  };
  failed(impl_->out->stop());  // the line still reaches stderr.txt
  const std::string err_failure = impl_->err->stop();
  failed(err_failure);
  impl_->command["exit_status"] = status;
  impl_->command["finished_utc"] = utc_now();
  impl_->command["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->t0).count();
  try {
    impl_->folder->replace("command.json", impl_->command.dump(2) + "\n");
  } catch (const std::exception& e) {
    failed(e.what());
  }
  return status;
}

RunRecord::~RunRecord() {
  if (!impl_->finished) finish(-1);
}

}  // namespace hopper::cli
