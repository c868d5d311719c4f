#include "gnuplot_render.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "hopper/common/message_text.hpp"
#include "output_files.hpp"
#include "stop_signals.hpp"

extern char** environ;

namespace hopper::cli {

namespace {

/// The gnuplot lines that select the terminal and output of one format.
std::string terminal_lines(const std::string& format, const std::string& name, int w, int h) {
  const std::string size = std::to_string(w) + "," + std::to_string(h);
  std::string terminal;
  if (format == "png") terminal = "pngcairo size " + size + " font 'Sans,10'";
  if (format == "svg") terminal = "svg size " + size + " font 'Sans,10'";
  // pdfcairo measures in inches: 150 pixels to the inch keeps the PNG's proportions and a
  // legible 10-point font on a page of 7-14 inches.
  if (format == "pdf") {
    std::ostringstream in;
    in << "pdfcairo size " << w / 150.0 << "in," << h / 150.0 << "in font 'Sans,10'";
    terminal = in.str();
  }
  return "set terminal " + terminal + "\nset output '" + name + "." + format + "'\n";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A PDF without its creation date (cairo writes "/CreationDate (D:YYYYMMDDhhmmssZ)").
std::string without_creation_date(const std::string& pdf) {
  static const std::regex date(R"(/CreationDate \(D:[0-9Z+'-]*\))");
  return std::regex_replace(pdf, date, "");
}

/// Ends gnuplot's process group: SIGTERM, then SIGKILL if it has not ended within a second.
void end_gnuplot(pid_t pid, int& status) {
  ::kill(-pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(-pid, SIGKILL);
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

/// Runs `gnuplot script` in `dir` with stderr into `log`, without a shell and in a process
/// group of its own, for at most `timeout_s`; "" on exit 0, else why not. A SIGINT/SIGTERM
/// ends gnuplot and throws Interrupted.
std::string run_gnuplot(const std::string& dir, const std::string& script, const std::string& log,
                        double timeout_s) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  std::string program = "gnuplot", file = script;
  char* argv[] = {program.data(), file.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, &attributes, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (rc != 0) return std::string("cannot start gnuplot: ") + std::strerror(rc);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return std::string("lost gnuplot: ") + std::strerror(errno);
    if (stop_signal() != 0) {
      end_gnuplot(pid, status);
      throw Interrupted("figures interrupted while gnuplot ran " + script);
    }
    if (std::chrono::steady_clock::now() > deadline) {
      end_gnuplot(pid, status);
      return "gnuplot did not finish within " + short_number(timeout_s) + " s (ended)";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFSIGNALED(status))
    return "gnuplot was killed by signal " + std::to_string(WTERMSIG(status));
  return "gnuplot exited with status " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

const std::vector<std::string>& figure_formats() {
  static const std::vector<std::string> formats = {"png", "svg", "pdf"};
  return formats;
}

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && access((d + "/gnuplot").c_str(), X_OK) == 0) return true;
  return false;
}

std::string render_figure(const std::string& dir, const std::string& name, const std::string& body,
                          int width, int height, bool run, const std::vector<std::string>& formats,
                          double timeout_s) {
  std::string script = "# Generated by `hopper figures`; run `gnuplot " + name +
                       ".gp` in this folder.\nset datafile separator comma\n";
  // Each format from a clean state: what one drawing set (margins, arrows, tics) would
  // otherwise carry into the next.
  for (const std::string& f : formats)
    script += terminal_lines(f, name, width, height) + "reset\nset datafile separator comma\n" +
              body + "\nunset multiplot\n";
  script += "set output\n";
  write_text_file(dir + "/" + name + ".gp", script);
  if (!run) return "";
  const std::string pdf = dir + "/" + name + ".pdf";
  const bool draws_pdf = std::find(formats.begin(), formats.end(), "pdf") != formats.end();
  const std::string old_pdf = draws_pdf ? read_file(pdf) : std::string();
  const std::string log = dir + "/" + name + ".log";
  const std::string failure = run_gnuplot(dir, name + ".gp", log, timeout_s);
  if (!failure.empty()) {
    spdlog::warn("{} on {}/{}.gp (see {}.log)", failure, dir, name, name);
    return failure;
  }
  std::remove(log.c_str());
  if (!old_pdf.empty()) {
    const std::string new_pdf = read_file(pdf);
    if (new_pdf != old_pdf && without_creation_date(new_pdf) == without_creation_date(old_pdf))
      write_text_file(pdf, old_pdf);
  }
  return "";
}

}  // namespace hopper::cli
