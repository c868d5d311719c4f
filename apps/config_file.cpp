#include "config_file.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <sstream>

#include "hopper/common/message_text.hpp"

namespace hopper::cli {
namespace {

/// What the last configuration read held: its name (from the check), its sections and keys
/// with their lines (for messages after CLI11 has parsed it).
struct ConfigSeen {
  std::string file;
  std::vector<std::pair<std::string, int>> sections;  ///< "[name]" headers, in order
  std::map<std::string, int> keys;                    ///< "section.key" (or "key") -> line
};
ConfigSeen& seen() {
  static ConfigSeen s;
  return s;
}

std::string where(int line) {
  return "--config " + quote_input(seen().file) + " line " + std::to_string(line);
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// Levels of a dotted TOML name ("a.b.c": 3).
int depth_of(const std::string& name) {
  return 1 + static_cast<int>(std::count(name.begin(), name.end(), '.'));
}

void check_depth(const std::string& name, int line, const char* what) {
  const int depth = depth_of(name);
  if (depth > kConfigMaxNesting)
    throw CLI::ConfigError(where(line) + ": TOML " + what + " nested " + std::to_string(depth) +
                           " levels deep (at most " + std::to_string(kConfigMaxNesting) + ")");
}

/// Records the sections and keys of `text` and refuses names nested too deep, before CLI11
/// builds its items (whose size grows with the square of the depth).
void scan(const std::string& text) {
  ConfigSeen& s = seen();
  s.sections.clear();
  s.keys.clear();
  std::istringstream in(text);
  std::string section;
  int line_no = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_no;
    const std::string line = trimmed(raw);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line[0] == '[') {
      const auto close = line.find(']');
      section = trimmed(line.substr(1, close == std::string::npos ? std::string::npos : close - 1));
      while (!section.empty() && section[0] == '[') section = trimmed(section.substr(1));
      check_depth(section, line_no, "table");
      s.sections.emplace_back(section, line_no);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trimmed(line.substr(0, eq));
    check_depth(key, line_no, "key");
    s.keys.emplace(section.empty() ? key : section + "." + key, line_no);
  }
}

bool is_global(const std::string& section) {
  std::string lower = section;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  return section.empty() || lower == "default";
}

/// Refuses a section other than the global one and `command`'s.
void check_sections(const std::string& command) {
  for (const auto& [section, line] : seen().sections) {
    if (is_global(section) || section == command) continue;
    throw CLI::ConfigError(where(line) + ": section [" + section + "] is not for hopper " +
                           command + " (its options would be ignored)");
  }
}

}  // namespace

std::vector<CLI::ConfigItem> TomlConfig::from_config(std::istream& input) const {
  // Read at most one byte past the limit: a file that grew since the check is refused too.
  std::string text(kConfigMaxBytes + 1, '\0');
  input.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (input.bad())
    throw CLI::ConfigError("--config: cannot read " + quote_input(seen().file) + ": " +
                           std::strerror(errno));
  text.resize(static_cast<std::size_t>(input.gcount()));
  if (text.size() > kConfigMaxBytes)
    throw CLI::ConfigError("--config: " + quote_input(seen().file) + " has more than " +
                           std::to_string(kConfigMaxBytes >> 20) +
                           " MB (a configuration is a few KB, as --write-config prints)");
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 byte-order mark
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{')
    throw CLI::ConfigError(
        "--config reads TOML (as --write-config prints); a JSON file of Table 1 "
        "parameters goes to the command's --params");
  scan(text);
  // The configuration is read once the command line is parsed: the command is known.
  const auto commands = app_->get_subcommands();
  if (!commands.empty()) check_sections(commands.front()->get_name());
  std::istringstream parsed(text);
  return CLI::ConfigTOML::from_config(parsed);
}

CLI::Validator config_file_check() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        seen().file = name;
        struct stat st {};
        if (stat(name.c_str(), &st) != 0)
          return "cannot read " + quote_input(name) + ": " + std::strerror(errno);
        if (!S_ISREG(st.st_mode))
          return quote_input(name) +
                 " is not a regular file (a configuration is a TOML file, as --write-config "
                 "prints)";
        if (static_cast<std::size_t>(st.st_size) > kConfigMaxBytes)
          return quote_input(name) + " has " + std::to_string(st.st_size) + " bytes, more than " +
                 std::to_string(kConfigMaxBytes >> 20) + " MB (a configuration is a few KB)";
        return "";
      },
      "FILE");
}

std::string config_error_text(const std::string& message) {
  const std::string prefix = "INI was not able to parse ";
  if (message.rfind(prefix, 0) != 0) return message;
  const std::string key = message.substr(prefix.size());
  const auto found = seen().keys.find(key);
  const auto dot = key.rfind('.');
  const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  const std::string head =
      found != seen().keys.end() ? where(found->second) : "--config " + quote_input(seen().file);
  return head + ": TOML key " + quote_input(name) +
         (section.empty() ? " is not a global option" : " in [" + section + "] is not an option") +
         " of hopper" + (section.empty() ? "" : " " + section);
}

}  // namespace hopper::cli
