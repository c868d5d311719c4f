#include "output_files.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper::cli {

void ensure_writable_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir) || access(dir.c_str(), W_OK) != 0) {
    throw InputError("output folder " + quote_input(dir) + " cannot be created or is not writable");
  }
}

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

void write_text_file(const std::string& path, const std::string& text) {
  write_file_atomically(path, text);
}

bool stderr_is_terminal() { return isatty(fileno(stderr)) != 0; }

}  // namespace hopper::cli
