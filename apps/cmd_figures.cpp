// `hopper figures`: the analogues of the paper's figures 5-10 and fig. 11 (P_H-LIM2 fronts),
// or figs. 5-10 for a user's own profiles (--activation), rendered with gnuplot (PNG, SVG,
// PDF), with the CSV data behind every figure beside it in <out-dir>/data/. Without gnuplot
// the command says so and still writes the data and the .gp scripts.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "gnuplot_render.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/figure_scripts.hpp"
#include "hopper/experiments/figures_request.hpp"
#include "hopper/experiments/paper_reference.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "request_options.hpp"
#include "search_commands.hpp"

namespace hopper::cli {
namespace {

struct FiguresArgs {
  RequestOptions<FiguresRequest> request;
  SystemOptions system;  // of a CSV --activation (a JSON records its own)
  bool no_render = false;
  std::vector<std::string> formats;  // empty: all of figure_formats()
  double gnuplot_timeout = kGnuplotTimeout;
};

int run_figures(FiguresArgs& args) {
  std::vector<std::string> formats = listed_names(args.formats);
  if (formats.empty()) formats = figure_formats();
  for (const std::string& f : formats)
    if (std::find(figure_formats().begin(), figure_formats().end(), f) == figure_formats().end())
      throw InputError("--format: " + quote_input(f) + " is not one of png, svg, pdf");
  FiguresRequest request = args.request.request();
  // Each --activation as --activation alone would read it (cli_common's profile_request).
  for (const std::string& f : request.profile_files)
    request.profiles.push_back(
        {f, with_option("--activation", [&] { return profile_request(args.system, f); })});
  const bool render = !args.no_render && gnuplot_available();
  if (!args.no_render && !render) {
    spdlog::warn(
        "gnuplot not found: writing the CSV data and .gp scripts only "
        "(install gnuplot and run `gnuplot <name>.gp` in {})",
        request.output_folder());
  }
  Progress bar("figures", 14, !global_flags().quiet);
  request.progress = [&bar](const std::string& label, int, int total) {
    bar.set_total(static_cast<std::size_t>(total));
    bar.step(label);
  };
  request.note = [](const std::string& text) { spdlog::warn("{}", text); };
  const FiguresRun run = run_figures(request);
  const FigureSet& set = run.set;

  // Each figure drawn, remembering those gnuplot failed on ("<name>: why").
  std::vector<std::string> failed;
  for (const FigureScript& f : figure_scripts(set)) {
    const std::string why = render_figure(run.out_dir, f.name, f.body, f.width, f.height, render,
                                          formats, args.gnuplot_timeout);
    if (!why.empty()) failed.push_back(f.name + ": " + why);
  }

  const nlohmann::json manifest = write_figures_manifest(run, render, failed);
  if (global_flags().json) print_json(manifest);
  if (!failed.empty()) {
    const std::string first = failed.front().substr(0, failed.front().find(':'));
    throw ComputationError("gnuplot failed on " + std::to_string(failed.size()) +
                           " figure(s), the first " + failed.front() + " (see " + run.out_dir +
                           "/" + first + ".log); " + run.out_dir +
                           "/manifest.json lists them, the data and .gp scripts are written");
  }
  if (!global_flags().json) {
    spdlog::info("figures {} in {} ({} data files)", render ? "rendered" : "scripted", run.out_dir,
                 run.set.tables.size());
  }
  return 0;
}

const CommandRegistrar register_figures(FiguresRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<FiguresArgs>();
  args->request.add_to(sub, FiguresRequest::fields());
  args->system.add_to(sub);
  sub.add_flag("--no-render", args->no_render, "write data and scripts, do not run gnuplot");
  sub.add_option("--format", args->formats,
                 "image formats, e.g. png,pdf (default: png,svg,pdf; PDF by pdfcairo)");
  sub.add_option("--gnuplot-timeout", args->gnuplot_timeout,
                 "seconds gnuplot may take for one figure before it is ended (a failed figure)")
      ->capture_default_str()
      ->check(number_in(0.01, 86400));
  return [args] { return run_figures(*args); };
});

}  // namespace
}  // namespace hopper::cli
