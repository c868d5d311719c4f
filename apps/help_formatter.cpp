#include "help_formatter.hpp"

#include <sstream>

namespace hopper::cli {

std::string wrap_words(const std::string& text, std::size_t width) {
  std::string out;
  std::size_t line = 0;  // characters on the current line
  std::istringstream paragraphs(text);
  bool first_paragraph = true;
  for (std::string paragraph; std::getline(paragraphs, paragraph);) {
    if (!first_paragraph) out += '\n';
    first_paragraph = false;
    line = 0;
    std::istringstream words(paragraph);
    for (std::string word; words >> word;) {
      if (line > 0 && line + 1 + word.size() > width) {
        out += '\n';
        line = 0;
      } else if (line > 0) {
        out += ' ';
        ++line;
      }
      out += word;
      line += word.size();
    }
  }
  if (!text.empty() && text.back() == '\n') out += '\n';  // getline dropped the last one
  return out;
}

std::string WrappingFormatter::make_subcommand(const CLI::App* sub) const {
  std::stringstream out;
  CLI::detail::format_help(out, sub->get_display_name(),
                           wrap_words(sub->get_description(), kHelpWidth - get_column_width()),
                           get_column_width());
  return out.str();
}

}  // namespace hopper::cli
