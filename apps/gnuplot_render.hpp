#pragma once
// Rendering a figure with gnuplot: one plot body, written once as a .gp script that draws
// it to each requested format -- PNG (pngcairo), SVG, PDF (pdfcairo). gnuplot is started
// without a shell (posix_spawnp, in the figure's folder), so any folder name works.
#include <string>
#include <vector>

namespace hopper::cli {

/// The formats render_figure can draw: png, svg, pdf.
const std::vector<std::string>& figure_formats();

/// True when an executable `gnuplot` is on PATH.
bool gnuplot_available();

/// gnuplot draws a figure in seconds; one that takes this long hangs.
inline constexpr double kGnuplotTimeout = 300;

/// Writes <dir>/<name>.gp drawing `body` into <name>.<format> for each of `formats` (paths
/// relative to dir) and, if `run`, runs gnuplot in dir, ending it after `timeout_s` seconds. A
/// PDF that differs from the one already there only in its creation date is left as it was
/// (cairo stamps the time into every PDF; a rerun would otherwise change a committed file with
/// no change of content). Returns "" when drawn (or not run), else why gnuplot failed (its
/// messages are then in <dir>/<name>.log). A SIGINT/SIGTERM while gnuplot runs ends it and
/// throws Interrupted (stop_signals.hpp).
std::string render_figure(const std::string& dir, const std::string& name, const std::string& body,
                          int width, int height, bool run,
                          const std::vector<std::string>& formats = figure_formats(),
                          double timeout_s = kGnuplotTimeout);

}  // namespace hopper::cli
