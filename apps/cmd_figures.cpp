// `hopper figures`: the analogues of the paper's figures 5-10 and fig. 11 (P_H-LIM2 fronts),
// rendered with gnuplot (PNG
// and SVG), with the CSV data behind every figure beside it in <out-dir>/data/. Without
// gnuplot the command says so and still writes the data and the .gp scripts.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>

#include "cli_common.hpp"
#include "gnuplot_render.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/figure_set.hpp"
#include "hopper/experiments/paper_reference.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "search_commands.hpp"

namespace hopper::cli {
namespace {

struct FiguresArgs {
  std::string out_dir = "results/figures";
  std::string activations_dir, fronts_dir;  // empty: looked up (data_dirs.hpp)
  bool no_render = false;
  std::uint64_t seed = 1;
  std::vector<std::string> formats;  // empty: all of figure_formats()
};

/// gnuplot xtics naming each controller of fig. 9 ("a_S hill-hill" at its index) from the
/// legend the figure set writes ("<index>: <sym|asym> <system>" per line).
std::string lim_projection_xtics(const std::string& legend) {
  std::istringstream in(legend);
  std::string tics;
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    const auto space = line.find(' ', colon + 2);
    if (colon == std::string::npos || space == std::string::npos) continue;
    const std::string kind = line.substr(colon + 2, space - colon - 2);
    const std::string label = (kind == "sym" ? "a_S " : "a_H ") + line.substr(space + 1);
    tics += (tics.empty() ? "" : ", ") + ("'" + label + "' " + line.substr(0, colon));
  }
  const int last = static_cast<int>(std::count(legend.begin(), legend.end(), '\n')) - 1;
  return "set xrange [-0.6:" + std::to_string(last) + ".6]\nset xtics rotate by 35 right (" + tics +
         ")\n";
}

int run_figures(FiguresArgs& args) {
  ensure_output_folder("--out-dir", args.out_dir);
  ensure_output_folder("--out-dir", args.out_dir + "/data");
  std::vector<std::string> formats = split_keys(args.formats);
  if (formats.empty()) formats = figure_formats();
  for (const std::string& f : formats)
    if (std::find(figure_formats().begin(), figure_formats().end(), f) == figure_formats().end())
      throw InputError("--format: " + quote_input(f) + " is not one of png, svg, pdf");
  const bool render = !args.no_render && gnuplot_available();
  if (!args.no_render && !render) {
    spdlog::warn(
        "gnuplot not found: writing the CSV data and .gp scripts only "
        "(install gnuplot and run `gnuplot <name>.gp` in {})",
        args.out_dir);
  }
  args.activations_dir = find_data_dir(DataKind::activations, args.activations_dir);
  args.fronts_dir = find_data_dir(DataKind::fronts, args.fronts_dir);
  FigureSetOptions opt;
  opt.activations_dir = args.activations_dir;
  opt.fronts_dir = args.fronts_dir;
  opt.seed = args.seed;
  Progress bar("figures", 14, !global_flags().quiet);
  opt.progress = [&bar](const std::string& label, int, int total) {
    bar.set_total(static_cast<std::size_t>(total));
    bar.step(label);
  };
  opt.note = [](const std::string& text) { spdlog::warn("{}", text); };
  const FigureSet set = compute_figure_set(opt);
  std::vector<std::string> written;
  for (const auto& [rel, table] : set.tables) {
    write_text_file(args.out_dir + "/" + rel, table.to_csv());
    written.push_back(rel);
  }
  write_text_file(args.out_dir + "/data/lim_projection_legend.txt", set.lim_projection_legend);

  // Fig. 5: cycles (rows y, F, a; columns the six systems).
  std::ostringstream f5;
  f5 << "set multiplot layout 3,6 title 'Hopping cycle from the apex: y, F, a against t'\n"
        "set grid\nset xtics 0.1\n";
  const char* rows5[3][2] = {{"2", "y [m]"}, {"($3/1000)", "F [kN]"}, {"4", "a [1]"}};
  // The curves of a panel; the key names them once, in the first force panel (its top right,
  // after the stance, is empty).
  struct Curve {
    const char* controller;
    const char* style;
    const char* name;
  };
  const Curve curves5[] = {{"sym", "lw 2 lc rgb '#1f77b4'", "a_S"},
                           {"asym", "lw 2 dt 2 lc rgb '#d62728'", "a_H (P_H only)"},
                           {"robust", "lw 2 dt 4 lc rgb '#2ca02c'", "robust a_H"},
                           {"paper", "lw 2 dt 3 lc rgb '#9467bd'", "paper-matched a_H"}};
  int panel = 0;
  for (auto& r : rows5) {
    for (const PaperSystem& paper : paper_table2()) {
      const std::string sys = to_string(paper.fl) + "-" + to_string(paper.fv);
      f5 << "set title '" << sys << "' noenhanced\nset xlabel 't [s]'\nset ylabel '" << r[1]
         << "'\n"
         << (panel == 6 ? "set key top right font ',8'\n" : "unset key\n") << "plot ";
      bool first = true;
      for (const Curve& c : curves5) {
        if (std::string(c.controller) != "sym" &&
            !set.has_table(figure_data_path("cycle", sys, c.controller)))
          continue;
        f5 << (first ? "" : ", ") << "'data/cycle_" << sys << "_" << c.controller
           << ".csv' every ::1 using 1:" << r[0] << " with lines " << c.style << " title '"
           << c.name << "'";
        first = false;
      }
      f5 << "\n";
      ++panel;
    }
  }
  render_figure(args.out_dir, "fig5_cycles", f5.str(), 2100, 1000, render, formats);

  // Fig. 6: return maps with fixed points; fig. 7: force-contraction loops.
  auto grid_figure = [&](const std::string& name, const std::string& title, const std::string& kind,
                         const std::string& xlabel, const std::string& ylabel, bool diagonal) {
    std::ostringstream b;
    b << "set multiplot layout 2,3 title '" << title << "'\nset grid\n";
    for (const PaperSystem& paper : paper_table2()) {
      const std::string sys = to_string(paper.fl) + "-" + to_string(paper.fv);
      b << "set title '" << sys << "' noenhanced\nset xlabel '" << xlabel << "'\nset ylabel '"
        << ylabel << "'\nplot 'data/" << kind << "_" << sys
        << "_sym.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'a_S'";
      const bool asym = set.has_table(figure_data_path(kind, sys, "asym"));
      if (asym)
        b << ", 'data/" << kind << "_" << sys
          << "_asym.csv' every ::1 using 1:2 with lines lw 2 dt 2 lc rgb '#d62728' title 'a_H'";
      if (diagonal) {
        b << ", x with lines lc rgb 'gray' notitle";
        // Stability in black and orange, apart from the controllers' blue and red curves;
        // the key names them once, in the first panel.
        const bool first = sys == to_string(paper_table2().front().fl) + "-" +
                                      to_string(paper_table2().front().fv);
        for (const char* ctl : {"sym", "asym"}) {
          if (std::string(ctl) == "asym" && !asym) continue;
          const bool named = first && std::string(ctl) == "sym";
          const std::string fp = "'data/fixedpoints_" + sys + "_" + ctl + ".csv' every ::1";
          b << ", " << fp
            << " using 1:($3 > 0.5 ? $1 : 1/0) with points pt 7 ps 1.5 lc rgb 'black' "
            << (named ? "title 'stable fixed point'" : "notitle") << ", " << fp
            << " using 1:($3 < 0.5 ? $1 : 1/0) with points pt 6 ps 1.5 lw 2 lc rgb '#ff7f0e' "
            << (named ? "title 'unstable fixed point'" : "notitle");
        }
      }
      b << "\n";
    }
    render_figure(args.out_dir, name, b.str(), 1500, 900, render, formats);
  };
  grid_figure("fig6_return_maps", "Apex return maps", "returnmap", "y_n [m]", "y_{n+1} [m]", true);
  grid_figure("fig7_force_contraction", "Force against contraction on the periodic orbit", "loop",
              "contraction l_0 - y [m]", "F [N]", false);

  // Fig. 8: hysteresis shrinking over successive cycles.
  std::ostringstream f8;
  f8 << "set multiplot layout 1,2 title 'Successive cycles from a perturbed apex, "
     << set.hysteresis_label
     << "' noenhanced\nset grid\nset xlabel 'contraction l_0 - y [m]'\nset ylabel 'F [N]'\n"
     << "set palette defined (1 '#d62728', 6 '#1f77b4')\nset cbrange [1:6]\nset cblabel 'hop'\n";
  for (const char* which : {"above", "below"}) {
    const bool above = std::string(which) == "above";
    f8 << "set title 'start "
       << (above ? FigurePolicy::hysteresis_above : FigurePolicy::hysteresis_below) << " m "
       << (above ? "above" : "below") << " y*'\nplot 'data/hysteresis_" << which
       << ".csv' every ::1 using 2:3:1 with lines lw 2 palette notitle\n";
  }
  render_figure(args.out_dir, "fig8_hysteresis", f8.str(), 1300, 550, render, formats);

  // Fig. 9: LIM hyperspheres projected on y, one pair of bars per named controller.
  std::ostringstream f9;
  f9 << "set title 'LIM_1 and LIM_2 of the paper controllers, projected on y around y*'\n"
        "set grid\nset ylabel 'y [m]'\nset xlabel 'controller'\nset bmargin 8\nset lmargin 14\n"
        "set key outside right top\n"
     << lim_projection_xtics(set.lim_projection_legend)
     << "plot 'data/lim_projection.csv' every ::1 using ($1-0.12):2:($2-$3):($2+$3) "
        "with yerrorbars lw 2 lc rgb '#1f77b4' title 'LIM_1', "
        "'' every ::1 using ($1+0.12):2:($2-$4):($2+$4) with yerrorbars lw 2 lc rgb '#d62728' "
        "title 'LIM_2', "
        "1.0 with lines dt 2 lc rgb 'black' title 'touch-down l_0'\n";
  render_figure(args.out_dir, "fig9_lim_projection", f9.str(), 1100, 600, render, formats);

  // Fig. 10: trajectories started inside and outside the LIM2 circle.
  std::ostringstream f10;
  f10 << "set multiplot layout 2,2 title 'Trajectories from inside (blue) and outside (red) the "
         "LIM_2 circle'\nset grid\n";
  for (const Lim2Panel& p : set.lim2_panels) {
    const std::string& sys = p.system;
    const std::string& ctl = p.controller;
    const LimPoint& fp = p.fixed_point;
    const std::string& base = p.data_prefix;
    const HopStatus fate_in = p.fate_inside, fate_out = p.fate_outside;
    const double R = p.lim2;
    f10 << "set title '" << ctl << " " << sys << ": y-t_a plane, LIM_2 = " << R << "' noenhanced\n"
        << "set xlabel 'y [m]'\nset ylabel 't_a [s]'\nset size ratio -1\nset parametric\nset "
           "trange [0:2*pi]\n"
        << "plot " << fp[0] << "+" << R << "*cos(t), " << fp[1] << "+" << R
        << "*sin(t) with lines lc rgb 'black' title 'LIM_2 circle', '" << base
        << "_starts.csv' every ::1 using 1:($3 > 0.5 ? $2 : 1/0) with points pt 7 ps 1.5 lc rgb "
           "'blue' title 'inside', '"
        << base
        << "_starts.csv' every ::1 using 1:($3 < 0.5 ? $2 : 1/0) with points pt 7 ps 1.5 lc rgb "
           "'red' title 'outside'\n"
        << "unset parametric\nset size noratio\nset title 'y(t): inside " << to_string(fate_in)
        << ", outside " << to_string(fate_out)
        << "' noenhanced\nset xlabel 't [s]'\nset ylabel 'y [m]'\n"
        << "plot '" << base
        << "_inside.csv' every ::1 using 1:2 with lines lw 2 lc rgb 'blue' title 'inside', '"
        << base
        << "_outside.csv' every ::1 using 1:2 with lines lw 2 lc rgb 'red' title 'outside'\n";
  }
  if (!set.lim2_panels.empty())
    render_figure(args.out_dir, "fig10_lim2_trajectories", f10.str(), 1300, 1000, render, formats);

  // Fig. 11: the P_H-LIM2_verified fronts (colour: W_CE) with every controller marked.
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
  if (!set.pareto_systems.empty())
    render_figure(args.out_dir, "fig11_pareto", f11.str(), 1500, 900, render, formats);

  nlohmann::json manifest = {{"provenance", provenance({{"command", "hopper figures"}})},
                             {"seed", args.seed},
                             {"parameters", Parameters{}.to_json()},
                             {"activations_dir", args.activations_dir},
                             {"fronts_dir", args.fronts_dir},
                             {"rendered", render},
                             {"data", written}};
  // Same data as the manifest on disk: it keeps naming the run that wrote it (a rerun of the
  // main job then leaves a checkout clean).
  const std::string manifest_path = args.out_dir + "/manifest.json";
  if (!same_apart_from_provenance(manifest_path, manifest.dump(2) + "\n"))
    write_json_file(manifest_path, manifest);
  if (global_flags().json) {
    print_json(manifest);
  } else {
    spdlog::info("figures {} in {} ({} data files)", render ? "rendered" : "scripted", args.out_dir,
                 written.size());
  }
  return 0;
}

const CommandRegistrar reg(
    "figures", search_command_description("figures"), [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<FiguresArgs>();
      sub.add_option("--out-dir", args->out_dir, "folder for the figures")->capture_default_str();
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
      sub.add_option("--seed", args->seed, "seed of the LIM runs")
          ->capture_default_str()
          ->check(seed_range());
      return [args] { return run_figures(*args); };
    });

}  // namespace
}  // namespace hopper::cli
