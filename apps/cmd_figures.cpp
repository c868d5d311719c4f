// `hopper figures`: the analogues of the paper's figures 5-10 and fig. 11 (P_H-LIM2 fronts),
// or figs. 5-10 for a user's own profiles (--activation), rendered with gnuplot (PNG, SVG,
// PDF), with the CSV data behind every figure beside it in <out-dir>/data/. Without gnuplot
// the command says so and still writes the data and the .gp scripts.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "gnuplot_render.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/figures_request.hpp"
#include "hopper/experiments/paper_reference.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "search_commands.hpp"

namespace hopper::cli {
namespace {

struct FiguresArgs {
  std::string out_dir;   // empty: results/figures, or <first profile>_figures with --activation
  SystemOptions system;  // of a CSV --activation (a JSON records its own)
  std::vector<std::string> activation_files;
  std::string activations_dir, fronts_dir;  // empty: looked up (data_dirs.hpp)
  bool no_render = false;
  std::uint64_t seed = 1;
  std::vector<std::string> formats;  // empty: all of figure_formats()
  double gnuplot_timeout = kGnuplotTimeout;
};

/// gnuplot xtics naming each controller of fig. 9 ("a_S hill-hill" at its index) from the
/// legend the figure set writes ("<index>: <label> <system>" per line).
std::string lim_projection_xtics(const std::string& legend) {
  std::istringstream in(legend);
  std::string tics;
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    if (colon == std::string::npos) continue;
    tics += (tics.empty() ? "" : ", ") +
            ("'" + gnuplot_quoted(line.substr(colon + 2)) + "' " + line.substr(0, colon));
  }
  const int last = static_cast<int>(std::count(legend.begin(), legend.end(), '\n')) - 1;
  return "set xrange [-0.6:" + std::to_string(last) + ".6]\nset xtics rotate by 35 right (" + tics +
         ")\n";
}

/// A controller's line style: a_S blue, the P_H-only a_H and own profiles red dashed, the
/// robust a_H green, the paper-matched purple (the same in every figure).
std::string curve_style(const FigureController& c) {
  if (c.symmetric()) return "lw 2 lc rgb '#1f77b4'";
  if (c.controller == "robust") return "lw 2 dt 4 lc rgb '#2ca02c'";
  if (c.controller == "paper") return "lw 2 dt 3 lc rgb '#9467bd'";
  return "lw 2 dt 2 lc rgb '#d62728'";
}

/// A key's title for a controller: `name` in enhanced text (a_S), a file name as it is.
std::string curve_title(const FigureController& c, const std::string& name) {
  const bool file_name = c.controller.rfind("own", 0) == 0 && !c.symmetric();
  return "title '" + gnuplot_quoted(name) + "'" + (file_name ? " noenhanced" : "");
}

/// A panel's title: its system, and in a set of own profiles the profile it shows.
std::string panel_title(const FigureSet& set, const FigurePanel& p) {
  if (!set.own_profiles || p.curves.size() < 2) return p.system;
  return p.curves.back()->label + " on " + p.system;
}

/// gnuplot's layout for n panels: one row up to three, else two.
std::string panel_layout(std::size_t n) {
  const std::size_t rows = n > 3 ? 2 : 1;
  return std::to_string(rows) + "," + std::to_string((n + rows - 1) / rows);
}

/// Draws each figure, remembering those gnuplot failed on ("<name>: why").
struct Renderer {
  std::string out_dir;
  bool render = false;
  std::vector<std::string> formats;
  double timeout_s = kGnuplotTimeout;
  std::shared_ptr<std::vector<std::string>> failed = std::make_shared<std::vector<std::string>>();
  void operator()(const std::string& name, const std::string& script, int width, int height) const {
    const std::string why =
        render_figure(out_dir, name, script, width, height, render, formats, timeout_s);
    if (!why.empty()) failed->push_back(name + ": " + why);
  }
};

/// Fig. 5: cycles (rows y, F, a; a column per panel).
void draw_cycles(const FigureSet& set, const Renderer& draw) {
  const std::vector<FigurePanel> panels = set.panels(false);
  std::ostringstream f5;
  f5 << "set multiplot layout 3," << panels.size()
     << " title 'Hopping cycle from the apex: y, F, a against t'\nset grid\nset xtics 0.1\n";
  const char* rows5[3][2] = {{"2", "y [m]"}, {"($3/1000)", "F [kN]"}, {"4", "a [1]"}};
  // The key names the curves once, in the first force panel (its top right, after the
  // stance, is empty).
  std::size_t panel = 0;
  for (auto& r : rows5) {
    for (const FigurePanel& p : panels) {
      f5 << "set title '" << gnuplot_quoted(panel_title(set, p))
         << "' noenhanced\nset xlabel 't [s]'\nset ylabel '" << r[1] << "'\n"
         << (panel == panels.size() ? "set key top right font ',8'\n" : "unset key\n") << "plot ";
      for (std::size_t k = 0; k < p.curves.size(); ++k) {
        const FigureController& c = *p.curves[k];
        f5 << (k ? ", " : "") << "'" << figure_data_path("cycle", c.system, c.controller)
           << "' every ::1 using 1:" << r[0] << " with lines " << curve_style(c) << " "
           << curve_title(c, c.controller == "asym" ? "a_H (P_H only)" : c.label);
      }
      f5 << "\n";
      ++panel;
    }
  }
  draw("fig5_cycles", f5.str(), std::max<int>(700, 350 * static_cast<int>(panels.size())), 1000);
}

/// Figs. 6 and 7: a panel per system of `kind` curves (with fixed points on the diagonal).
void draw_grid(const FigureSet& set, const Renderer& draw, const std::string& name,
               const std::string& title, const std::string& kind, const std::string& xlabel,
               const std::string& ylabel, bool diagonal) {
  const std::vector<FigurePanel> panels = set.panels(true);
  std::ostringstream b;
  b << "set multiplot layout " << panel_layout(panels.size()) << " title '" << title
    << "'\nset grid\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const FigurePanel& p = panels[i];
    b << "set title '" << gnuplot_quoted(panel_title(set, p)) << "' noenhanced\nset xlabel '"
      << xlabel << "'\nset ylabel '" << ylabel << "'\nplot ";
    for (std::size_t k = 0; k < p.curves.size(); ++k) {
      const FigureController& c = *p.curves[k];
      b << (k ? ", " : "") << "'" << figure_data_path(kind, c.system, c.controller)
        << "' every ::1 using 1:2 with lines " << curve_style(c) << " "
        << curve_title(c, c.controller == "asym" ? "a_H" : c.label);
    }
    if (diagonal) {
      b << ", x with lines lc rgb 'gray' notitle";
      // Stability in black and orange, apart from the controllers' blue and red curves; the
      // key names them once, in the first panel.
      for (std::size_t k = 0; k < p.curves.size(); ++k) {
        const bool named = i == 0 && k == 0;
        const std::string fp = "'" +
                               figure_data_path("fixedpoints", p.system, p.curves[k]->controller) +
                               "' every ::1";
        b << ", " << fp << " using 1:($3 > 0.5 ? $1 : 1/0) with points pt 7 ps 1.5 lc rgb 'black' "
          << (named ? "title 'stable fixed point'" : "notitle") << ", " << fp
          << " using 1:($3 < 0.5 ? $1 : 1/0) with points pt 6 ps 1.5 lw 2 lc rgb '#ff7f0e' "
          << (named ? "title 'unstable fixed point'" : "notitle");
      }
    }
    b << "\n";
  }
  const int cols = panels.size() > 3 ? static_cast<int>((panels.size() + 1) / 2)
                                     : static_cast<int>(panels.size());
  draw(name, b.str(), std::max(700, 500 * cols), panels.size() > 3 ? 900 : 500);
}

/// Fig. 8: hysteresis shrinking over successive cycles.
void draw_hysteresis(const FigureSet& set, const Renderer& draw) {
  std::ostringstream f8;
  f8 << "set multiplot layout 1,2 title 'Successive cycles from a perturbed apex, "
     << gnuplot_quoted(set.hysteresis_label)
     << "' noenhanced\nset grid\nset xlabel 'contraction l_0 - y [m]'\nset ylabel 'F [N]'\n"
     << "set palette defined (1 '#d62728', 6 '#1f77b4')\nset cbrange [1:6]\nset cblabel 'hop'\n";
  for (const char* which : {"above", "below"}) {
    const bool above = std::string(which) == "above";
    f8 << "set title 'start "
       << (above ? FigurePolicy::hysteresis_above : FigurePolicy::hysteresis_below) << " m "
       << (above ? "above" : "below") << " y*'\nplot 'data/hysteresis_" << which
       << ".csv' every ::1 using 2:3:1 with lines lw 2 palette notitle\n";
  }
  draw("fig8_hysteresis", f8.str(), 1300, 550);
}

/// Fig. 9: LIM hyperspheres projected on y, one pair of bars per named controller.
void draw_lim_projection(const FigureSet& set, const Renderer& draw) {
  std::ostringstream f9;
  f9 << "set title 'LIM_1 and LIM_2 of "
     << (set.own_profiles ? "the profiles and a_S" : "the paper controllers")
     << ", projected on y around y*'\n"
        "set grid\nset ylabel 'y [m]'\nset xlabel 'controller'\nset key outside right top\n"
     << (set.own_profiles ? "set bmargin 14\nset lmargin 24\nset xtics noenhanced\n"
                          : "set bmargin 8\nset lmargin 14\n")
     << lim_projection_xtics(set.lim_projection_legend)
     << "plot 'data/lim_projection.csv' every ::1 using ($1-0.12):2:($2-$3):($2+$3) "
        "with yerrorbars lw 2 lc rgb '#1f77b4' title 'LIM_1', "
        "'' every ::1 using ($1+0.12):2:($2-$4):($2+$4) with yerrorbars lw 2 lc rgb '#d62728' "
        "title 'LIM_2', "
        "1.0 with lines dt 2 lc rgb 'black' title 'touch-down l_0'\n";
  draw("fig9_lim_projection", f9.str(), 1100, 600);
}

/// Fig. 10: trajectories started inside and outside the LIM2 circle.
void draw_lim2_trajectories(const FigureSet& set, const Renderer& draw) {
  if (set.lim2_panels.empty()) return;
  std::ostringstream f10;
  f10 << "set multiplot layout " << set.lim2_panels.size()
      << ",2 title 'Trajectories from inside (blue) and outside (red) the LIM_2 circle'\n"
         "set grid\n";
  for (const Lim2Panel& p : set.lim2_panels) {
    const LimPoint& fp = p.fixed_point;
    const std::string& base = p.data_prefix;
    const double R = p.lim2;
    f10 << "set title '" << gnuplot_quoted(p.controller + " " + p.system)
        << ": y-t_a plane, LIM_2 = " << R << "' noenhanced\n"
        << "set xlabel 'y [m]'\nset ylabel 't_a [s]'\nset size ratio -1\nset parametric\nset "
           "trange [0:2*pi]\n"
        << "plot " << fp[0] << "+" << R << "*cos(t), " << fp[1] << "+" << R
        << "*sin(t) with lines lc rgb 'black' title 'LIM_2 circle', '" << base
        << "_starts.csv' every ::1 using 1:($3 > 0.5 ? $2 : 1/0) with points pt 7 ps 1.5 lc rgb "
           "'blue' title 'inside', '"
        << base
        << "_starts.csv' every ::1 using 1:($3 < 0.5 ? $2 : 1/0) with points pt 7 ps 1.5 lc rgb "
           "'red' title 'outside'\n"
        << "unset parametric\nset size noratio\nset title 'y(t): inside "
        << to_string(p.fate_inside) << ", outside " << to_string(p.fate_outside)
        << "' noenhanced\nset xlabel 't [s]'\nset ylabel 'y [m]'\n"
        << "plot '" << base
        << "_inside.csv' every ::1 using 1:2 with lines lw 2 lc rgb 'blue' title 'inside', '"
        << base
        << "_outside.csv' every ::1 using 1:2 with lines lw 2 lc rgb 'red' title 'outside'\n";
  }
  draw("fig10_lim2_trajectories", f10.str(), 1300, 500 * static_cast<int>(set.lim2_panels.size()));
}

/// Fig. 11: the P_H-LIM2_verified fronts (colour: W_CE) with every controller marked.
void draw_pareto(const FigureSet& set, const Renderer& draw) {
  if (set.pareto_systems.empty()) return;
  std::ostringstream f11;
  f11 << "set multiplot layout 2,3 title 'Height against verified robustness: the front "
         "(colour: W_CE) and every controller'\nset grid\nset logscale y\nset xlabel 'P_H [1]'\n"
         "set ylabel 'LIM_2 verified [1]'\nset cblabel 'W_CE [J]'\nset palette rgb 33,13,10\n";
  const char* marks[5][3] = {{"7", "#1f77b4", "a_S"},
                             {"5", "#d62728", "a_H (P_H only)"},
                             {"9", "#2ca02c", "robust a_H"},
                             {"13", "#9467bd", "paper-matched a_H"},
                             {"3", "black", "paper a_H at its Table 2 LIM_2"}};
  bool keyed11 = false;
  for (const std::string& sys : set.pareto_systems) {
    f11 << "set title '" << sys << "' noenhanced\n"
        << (keyed11 ? "unset key\n" : "set key bottom left font ',8'\n") << "plot ";
    const std::string front = "data/pareto_" + sys + "_front.csv";
    if (set.has_table(front)) {
      f11 << "'" << front << "' every ::1 using 1:2:3 with points pt 7 ps 0.8 palette "
          << "title 'front member', ";
    }
    const std::string markers = "'data/pareto_" + sys + "_markers.csv' every ::1";
    for (int k = 0; k < 5; ++k) {
      f11 << (k ? ", " : "") << markers << " using 1:($3 == " << k << " ? $2 : 1/0) with points pt "
          << marks[k][0] << " ps 2 lc rgb '" << marks[k][1] << "' title '" << marks[k][2] << "'";
    }
    f11 << "\n";
    keyed11 = true;
  }
  draw("fig11_pareto", f11.str(), 1500, 900);
}

int run_figures(FiguresArgs& args) {
  std::vector<std::string> formats = split_keys(args.formats);
  if (formats.empty()) formats = figure_formats();
  for (const std::string& f : formats)
    if (std::find(figure_formats().begin(), figure_formats().end(), f) == figure_formats().end())
      throw InputError("--format: " + quote_input(f) + " is not one of png, svg, pdf");
  FiguresRequest request;
  request.out_dir = args.out_dir;
  // Each --activation as --activation alone would read it (cli_common's profile_request).
  for (const std::string& f : args.activation_files)
    request.profiles.push_back(
        {f, with_option("--activation", [&] { return profile_request(args.system, f); })});
  request.activations_dir = args.activations_dir;
  request.fronts_dir = args.fronts_dir;
  request.seed = args.seed;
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

  const Renderer draw{run.out_dir, render, formats, args.gnuplot_timeout};
  draw_cycles(set, draw);
  draw_grid(set, draw, "fig6_return_maps", "Apex return maps", "returnmap", "y_n [m]",
            "y_{n+1} [m]", true);
  draw_grid(set, draw, "fig7_force_contraction", "Force against contraction on the periodic orbit",
            "loop", "contraction l_0 - y [m]", "F [N]", false);
  draw_hysteresis(set, draw);
  draw_lim_projection(set, draw);
  draw_lim2_trajectories(set, draw);
  draw_pareto(set, draw);

  const std::vector<std::string>& failed = *draw.failed;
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

const CommandRegistrar register_figures(
    "figures", search_command_description("figures"), [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<FiguresArgs>();
      sub.add_option("--out-dir", args->out_dir,
                     "folder for the figures (default: results/figures; with --activation "
                     "<first profile's name>_figures)");
      sub.add_option("--activation", args->activation_files,
                     "draw figs. 5-10 for these profiles (repeatable), each beside the a_S of "
                     "its system, instead of the paper's controllers");
      args->system.add_to(sub);
      sub.add_option("--activations-dir", args->activations_dir,
                     "folder of the baselines {asym,robust,paper}_<fl>-<fv>.json (" +
                         data_lookup_help(DataKind::activations) + ")");
      sub.add_option("--fronts-dir", args->fronts_dir,
                     "folder of the fronts front_<fl>-<fv>.csv (fig. 11; `hopper baselines "
                     "--fronts`; " +
                         data_lookup_help(DataKind::fronts) + ")");
      sub.add_flag("--no-render", args->no_render, "write data and scripts, do not run gnuplot");
      sub.add_option("--format", args->formats,
                     "image formats, e.g. png,pdf (default: png,svg,pdf; PDF by pdfcairo)");
      sub.add_option("--gnuplot-timeout", args->gnuplot_timeout,
                     "seconds gnuplot may take for one figure before it is ended (a failed "
                     "figure)")
          ->capture_default_str()
          ->check(number_in(0.01, 86400));
      sub.add_option("--seed", args->seed, "seed of the LIM runs")
          ->capture_default_str()
          ->check(seed_range());
      return [args] { return run_figures(*args); };
    });

}  // namespace
}  // namespace hopper::cli
