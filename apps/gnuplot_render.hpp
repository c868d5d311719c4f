#pragma once
// Rendering a figure with gnuplot: one plot body, written once as a .gp script that draws
// it to PNG (pngcairo) and SVG.
#include <string>

namespace hopper::cli {

bool gnuplot_available();

/// Writes <dir>/<name>.gp drawing `body` into <name>.png and <name>.svg (paths relative to
/// dir) and, if `run`, runs gnuplot in dir. Returns false if gnuplot failed.
bool render_figure(const std::string& dir, const std::string& name, const std::string& body,
                   int width, int height, bool run);

}  // namespace hopper::cli
