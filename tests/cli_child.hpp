#pragma once
// Running the `hopper` binary (HOPPER_CLI_PATH) as a child process for the command-line
// tests: argv without a shell, stdout and stderr captured in files, a working directory of
// its own, a bounded wait, and signals sent to it mid-run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace hopper::test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) out.push_back(line);
  return out;
}

struct Finished {
  int exit_code = -1;  ///< exit status, or -1 if killed by a signal
  int signal = 0;      ///< the signal that killed it, 0 if it exited
  std::string out, err;
};

/// A running `hopper` process.
class CliChild {
 public:
  /// Starts `hopper args...` in `cwd`; stdout/stderr go to files outside `cwd`. `in_child`,
  /// if given, runs in the child just before the exec (e.g. to point stdout at /dev/full or
  /// set a resource limit; system calls only).
  CliChild(const std::vector<std::string>& args, const std::string& cwd,
           const std::function<void()>& in_child = {}) {
    static int serial = 0;
    const std::string tag = std::to_string(getpid()) + "_" + std::to_string(++serial);
    out_path_ = ::testing::TempDir() + "hopper_stdout_" + tag;
    err_path_ = ::testing::TempDir() + "hopper_stderr_" + tag;
    std::vector<std::string> argv_s{HOPPER_CLI_PATH};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    pid_ = fork();
    if (pid_ == 0) {
      if (chdir(cwd.c_str()) != 0) _exit(125);
      const int out = open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in = open("/dev/null", O_RDONLY);
      if (out < 0 || err < 0 || in < 0) _exit(125);
      dup2(in, 0);
      dup2(out, 1);
      dup2(err, 2);
      if (in_child) in_child();
      std::vector<char*> argv;
      for (auto& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  CliChild(const CliChild&) = delete;
  CliChild& operator=(const CliChild&) = delete;
  ~CliChild() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    unlink(out_path_.c_str());
    unlink(err_path_.c_str());
  }

  /// Waits until `ready()` holds (polled every 10 ms) or the child ends or `timeout_s`
  /// passes; true if `ready()` held while the child was still running.
  bool wait_until(const std::function<bool()>& ready, double timeout_s = 120) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (ready()) return true;
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        status_ = status;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  /// True once stderr holds a line containing `text`.
  bool stderr_contains(const std::string& text) const {
    return read_file(err_path_).find(text) != std::string::npos;
  }

  void send(int sig) {
    if (!reaped_) kill(pid_, sig);
  }

  /// Waits (at most `timeout_s`, then SIGKILL) for the end and collects the outputs.
  Finished finish(double timeout_s = 300) {
    if (!reaped_) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
      while (waitpid(pid_, &status_, WNOHANG) != pid_) {
        if (std::chrono::steady_clock::now() > end) {
          kill(pid_, SIGKILL);
          waitpid(pid_, &status_, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      reaped_ = true;
    }
    Finished f;
    if (WIFEXITED(status_)) f.exit_code = WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) f.signal = WTERMSIG(status_);
    f.out = read_file(out_path_);
    f.err = read_file(err_path_);
    return f;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::string out_path_, err_path_;
};

/// Runs `hopper args...` in `cwd` to the end.
inline Finished run_cli(const std::vector<std::string>& args, const std::string& cwd) {
  CliChild child(args, cwd);
  return child.finish();
}

}  // namespace hopper::test
