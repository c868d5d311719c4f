#pragma once
// The commands of the sibling executable `hopper-search` (CMakeLists.txt,
// HOPPER_SEARCH_COMMAND_SOURCES): they need pagmo, whose load alone would cost the `hopper`
// binary ~30 ms and ~35 MB per start (docs/performance.md). Their one list of names and
// descriptions: `hopper` prints it in --help and hands these commands over, each command
// registers itself with its entry, so the two binaries cannot disagree.
#include <cstring>

namespace hopper::cli {

struct SearchCommand {
  const char* name;
  const char* description;
};

inline constexpr SearchCommand kSearchCommands[] = {
    {"baselines",
     "regenerate the six baseline controllers a_H (Table 2) by GA: asym_ (P_H), --robust, "
     "--match-paper"},
    {"compare", "score and rank controllers on every measure beside the paper's Table 2"},
    {"continue", "continue the periodic orbits of a fixed signal in one parameter (folds, PD)"},
    {"figures", "render the analogues of the paper's figures 5-10 and fig. 11 (gnuplot, CSV data)"},
    {"ga", "search an activation profile with the genetic algorithm, or a Pareto front"},
    {"merge", "join the shard files of a sweep into the full result"},
    {"sweep", "grid over one or two parameters: fixed points, measures and LIM per point"},
};

/// The description of a search command ("" for a name not in the list).
inline const char* search_command_description(const char* name) {
  for (const auto& c : kSearchCommands)
    if (std::strcmp(c.name, name) == 0) return c.description;
  return "";
}

}  // namespace hopper::cli
