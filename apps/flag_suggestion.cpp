#include "flag_suggestion.hpp"

#include <algorithm>

namespace hopper::cli {
namespace {

/// Levenshtein distance (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The long names ("--fl") of the options of `app`.
void long_names(const CLI::App& app, std::vector<std::string>& into) {
  for (const CLI::Option* opt : app.get_options({}))
    for (const std::string& n : opt->get_lnames()) into.push_back("--" + n);
}

}  // namespace

std::string flag_suggestion(const CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> known;
  long_names(app, known);
  for (const CLI::App* sub : app.get_subcommands()) long_names(*sub, known);
  for (const std::string& arg : args) {
    if (arg.rfind("--", 0) != 0 || arg.size() < 3) continue;
    const std::string flag = arg.substr(0, arg.find('='));
    if (std::find(known.begin(), known.end(), flag) != known.end()) continue;
    std::string best;
    std::size_t best_distance = 3;  // at most 2 edits
    for (const std::string& k : known) {
      const std::size_t d = edit_distance(flag, k);
      if (d < best_distance && 2 * d < flag.size() - 2) {
        best = k;
        best_distance = d;
      }
    }
    return best.empty() ? "" : " (did you mean " + best + "?)";
  }
  return "";
}

}  // namespace hopper::cli
