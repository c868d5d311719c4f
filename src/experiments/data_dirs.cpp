#include "hopper/experiments/data_dirs.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

// Set by CMake for this file only: the configured install prefix's data folder and the
// source tree's results folder.
#ifndef HOPPER_INSTALL_DATADIR
#define HOPPER_INSTALL_DATADIR ""
#endif
#ifndef HOPPER_SOURCE_RESULTS
#define HOPPER_SOURCE_RESULTS ""
#endif

namespace hopper {
namespace {

bool is_folder(const std::string& path) {
  std::error_code ec;
  return !path.empty() && std::filesystem::is_directory(path, ec);
}

/// The folder of the running executable (empty when /proc/self/exe cannot be read).
std::string executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::mutex& package_data_mutex() {
  static std::mutex m;
  return m;
}

std::string& package_data_storage() {
  static std::string dir;
  return dir;
}

}  // namespace

void set_package_data_dir(const std::string& dir) {
  const std::lock_guard<std::mutex> lock(package_data_mutex());
  package_data_storage() = dir;
}

std::string package_data_dir() {
  const std::lock_guard<std::mutex> lock(package_data_mutex());
  return package_data_storage();
}

std::string to_string(DataKind kind) {
  return kind == DataKind::activations ? "activations" : "fronts";
}

std::string local_data_dir(DataKind kind) { return "results/" + to_string(kind); }

std::vector<std::string> data_dir_candidates(DataKind kind) {
  const std::string sub = to_string(kind);
  std::vector<std::string> out;
  if (const char* data = std::getenv("HOPPER_DATA"); data && *data)
    out.push_back(std::string(data) + "/" + sub);
  out.push_back(local_data_dir(kind));
  if (const std::string package = package_data_dir(); !package.empty())
    out.push_back(package + "/" + sub);
  if (const std::string exe = executable_dir(); !exe.empty())
    out.push_back(exe + "/../share/hopper/" + sub);
  if (*HOPPER_INSTALL_DATADIR) out.push_back(std::string(HOPPER_INSTALL_DATADIR) + "/" + sub);
  if (*HOPPER_SOURCE_RESULTS) out.push_back(std::string(HOPPER_SOURCE_RESULTS) + "/" + sub);
  return out;
}

std::string find_data_dir(DataKind kind, const std::string& explicit_dir) {
  if (!explicit_dir.empty()) return explicit_dir;
  if (const char* data = std::getenv("HOPPER_DATA"); data && *data) {
    const std::string dir = std::string(data) + "/" + to_string(kind);
    if (!is_folder(dir))
      throw InputError("HOPPER_DATA is set, but " + quote_input(dir) + " is not a folder");
    return dir;
  }
  for (const std::string& dir : data_dir_candidates(kind))
    if (is_folder(dir)) return std::filesystem::path(dir).lexically_normal().string();
  return local_data_dir(kind);
}

std::string data_lookup_help(DataKind kind) {
  const std::string sub = to_string(kind);
  const std::string package = package_data_dir();
  return "default: the first existing of $HOPPER_DATA/" + sub + ", ./results/" + sub +
         (package.empty() ? std::string() : ", " + package + "/" + sub) +
         ", <prefix>/share/hopper/" + sub + ", the source tree's results/" + sub;
}

}  // namespace hopper
