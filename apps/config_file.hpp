#pragma once
// Reading `--config FILE` (CLI11's TOML reader) as hostile input: the file must be a regular
// file of at most kConfigMaxBytes (a device or FIFO would be read for ever or block), its
// tables and keys are nested at most kConfigMaxNesting levels (CLI11's memory grows with the
// square of the depth), a UTF-8 byte-order mark is skipped, and a line that names no option
// or sets another command's options is refused with the file's line.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>
#include <vector>

namespace hopper::cli {

/// Configurations are a few KB (--write-config); 1 MB is far above any real one.
inline constexpr std::size_t kConfigMaxBytes = 1 << 20;
/// Sections are one level (`[<command>]`); dotted keys and tables add a few at most.
inline constexpr int kConfigMaxNesting = 16;

/// CLI11's TOML reader with the limits above; refuses a JSON file with a pointer to the option
/// that reads one (the TOML reader would take `{"Fmax": 2000}` for an odd option name).
/// A `[section]` other than the command's is refused: CLI11 would set that command's options
/// and run this one with its defaults.
class TomlConfig : public CLI::ConfigTOML {
 public:
  /// `app`: the top-level application, whose parsed subcommand names the allowed section.
  explicit TomlConfig(const CLI::App* app) : app_(app) {}
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;

 private:
  const CLI::App* app_;
};

/// The check of --config's value, run before CLI11 opens the file: an existing regular file
/// of at most kConfigMaxBytes.
CLI::Validator config_file_check();

/// CLI11's "INI was not able to parse <key>" as "--config 'FILE' line N: ..." naming the key;
/// any other message unchanged.
std::string config_error_text(const std::string& message);

}  // namespace hopper::cli
