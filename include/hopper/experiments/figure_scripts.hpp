#pragma once
// The gnuplot scripts of figures 5-11, written from a figure set (figure_set.hpp): each
// figure's plot body — panels placed by their margins, one key below them, the paper's
// stable/unstable colours, typeset labels — as text for a renderer to run (the CLI's
// apps/gnuplot_render.hpp writes <name>.gp around it and runs gnuplot). The data files the
// bodies plot are the set's tables, by their paths relative to the output folder.
#include <string>
#include <vector>

#include "hopper/experiments/figure_set.hpp"

namespace hopper {

struct FigureScript {
  std::string name;  ///< "fig6_return_maps": the file names <name>.gp, <name>.png, ...
  std::string body;  ///< the plot body (no terminal or output: the renderer sets them)
  int width = 0;     ///< [px]
  int height = 0;    ///< [px]
};

/// The bodies of figures 5-10 and, when the set has fronts, fig. 11.
std::vector<FigureScript> figure_scripts(const FigureSet& set);

/// `text` for the inside of a single-quoted gnuplot string (a quote is doubled, a newline
/// dropped), e.g. a file name in a title.
std::string gnuplot_quoted(const std::string& text);

}  // namespace hopper
