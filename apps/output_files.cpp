#include "output_files.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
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

namespace {

/// `text` without the lines that begin with `prefix`.
std::string without_lines(const std::string& text, const std::string& prefix) {
  if (prefix.empty()) return text;
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) != 0) out += line + "\n";
  return out;
}

}  // namespace

bool same_apart_from_provenance(const std::string& path, const std::string& text,
                                const std::string& provenance_prefix) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream old;
  old << in.rdbuf();
  if (!in.good() && !in.eof()) return false;
  const std::string before = old.str();
  if (before == text) return true;
  nlohmann::json a = nlohmann::json::parse(before, nullptr, false);
  nlohmann::json b = nlohmann::json::parse(text, nullptr, false);
  if (!a.is_discarded() && !b.is_discarded() && a.is_object() && b.is_object()) {
    a.erase("provenance");
    b.erase("provenance");
    return a == b;
  }
  return !provenance_prefix.empty() &&
         without_lines(before, provenance_prefix) == without_lines(text, provenance_prefix);
}

bool stderr_is_terminal() { return isatty(fileno(stderr)) != 0; }

}  // namespace hopper::cli
