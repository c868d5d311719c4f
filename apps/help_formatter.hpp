#pragma once
// --help within 100 columns. CLI11 prints an option's or a command's help on one line however
// long it is; this formatter wraps it at word boundaries under its column (CLI11 indents what
// follows each newline of a description to that column).
#include <CLI/CLI.hpp>
#include <string>

namespace hopper::cli {

constexpr std::size_t kHelpWidth = 100;

/// `text` with newlines between words so that no line is longer than `width` (a word longer
/// than that stays whole); existing newlines are kept.
std::string wrap_words(const std::string& text, std::size_t width);

class WrappingFormatter : public CLI::Formatter {
 public:
  std::string make_option_desc(const CLI::Option* opt) const override {
    return wrap_words(CLI::Formatter::make_option_desc(opt), kHelpWidth - get_column_width());
  }
  std::string make_subcommand(const CLI::App* sub) const override;
  std::string make_description(const CLI::App* app) const override {
    return wrap_words(CLI::Formatter::make_description(app), kHelpWidth);
  }
  std::string make_footer(const CLI::App* app) const override {
    return wrap_words(CLI::Formatter::make_footer(app), kHelpWidth);
  }
};

}  // namespace hopper::cli
