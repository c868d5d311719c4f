#include "output_files.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper::cli {

void ensure_output_folder(const std::string& flag, const std::string& dir) {
  try {
    ensure_writable_folder(dir);
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.what());
  }
}

void check_output_option(const std::string& flag, const std::string& path) {
  if (path.empty()) return;
  try {
    check_output_path(path);
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.what());
  }
}

void check_output_folder(const std::string& flag, const std::string& dir) {
  if (dir.empty()) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(dir);
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec))
      throw InputError(flag + ": " + quote_input(dir) + " exists and is not a folder");
    if (access(dir.c_str(), W_OK | X_OK) != 0)
      throw InputError(flag + ": folder " + quote_input(dir) + " is not writable");
    return;
  }
  fs::path parent = p.parent_path();
  while (!parent.empty() && !fs::exists(parent, ec)) parent = parent.parent_path();
  const std::string base = parent.empty() ? "." : parent.string();
  if (!fs::is_directory(base, ec) || access(base.c_str(), W_OK | X_OK) != 0)
    throw InputError(flag + ": output folder " + quote_input(dir) + " cannot be created (" +
                     quote_input(base) + " is not a writable folder)");
}

void write_text_file(const std::string& path, const std::string& text) {
  write_file_atomically(path, text);
}

bool stderr_is_terminal() { return isatty(fileno(stderr)) != 0; }

int flush_stdout(int status) {
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int err = errno;
  if (flushed && !std::ferror(stdout) && !std::cout.bad()) return status;
  if (status != 0) return status;  // its error line is said already
  // An earlier write that failed left no errno behind.
  if (!flushed && err != 0)
    spdlog::error("cannot write stdout: {}", std::strerror(err));
  else
    spdlog::error("cannot write stdout (a write failed)");
  return 1;
}

}  // namespace hopper::cli
