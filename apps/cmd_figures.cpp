// `hopper figures`: the analogues of the paper's figures 5-10, rendered with gnuplot (PNG
// and SVG), with the CSV data behind every figure beside it in <out-dir>/data/. Without
// gnuplot the command says so and still writes the data and the .gp scripts.
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "cli_common.hpp"
#include "gnuplot_render.hpp"
#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/figure_data.hpp"
#include "output_files.hpp"
#include "progress_bar.hpp"

namespace hopper::cli {
namespace {

struct FiguresArgs {
  std::string out_dir = "results/figures";
  std::string activations_dir = "results/activations";
  bool no_render = false;
  std::uint64_t seed = 1;
};

struct Ctl {
  std::string system, controller;  // controller: "sym" | "asym"
  std::shared_ptr<HopperModel> model;
  std::shared_ptr<Activation> activation;
  double y_star = 0;
};

std::string data_file(const std::string& kind, const Ctl& c) {
  return "data/" + kind + "_" + c.system + "_" + c.controller + ".csv";
}

int run_figures(const FiguresArgs& args) {
  ensure_writable_folder(args.out_dir);
  ensure_writable_folder(args.out_dir + "/data");
  const bool render = !args.no_render && gnuplot_available();
  if (!args.no_render && !render) {
    spdlog::warn(
        "gnuplot not found: writing the CSV data and .gp scripts only "
        "(install gnuplot and run `gnuplot <name>.gp` in {})",
        args.out_dir);
  }
  std::vector<std::string> written;
  auto save = [&](const std::string& rel, const Table& t) {
    write_text_file(args.out_dir + "/" + rel, t.to_csv());
    written.push_back(rel);
  };

  // The twelve controllers (asymmetric ones only where their profile exists).
  std::vector<Ctl> ctls;
  for (const auto& [fl, fv] : paper_systems()) {
    auto model = std::make_shared<HopperModel>(Parameters{}, fl, fv);
    const SymmetricDesign d = design_symmetric(*model);
    if (!d.ok) throw ComputationError(model->name() + ": " + d.message);
    ctls.push_back({model->name(), "sym", model, d.activation, d.y0});
    const std::string file = args.activations_dir + "/asym_" + model->name() + ".json";
    if (std::filesystem::exists(file)) {
      const LoadedProfile p = read_profile_file(file);
      auto act = activation_from_json(p.document["activation"], *model);
      const FixedPoint fp =
          find_periodic_orbit(*model, *act, p.document["orbit"]["y_max"].get<double>());
      if (fp.converged) ctls.push_back({model->name(), "asym", model, act, fp.y});
    } else {
      spdlog::warn(
          "{} missing (run `hopper baselines`): figures show the symmetric controller only", file);
    }
  }
  ProgressBar bar("figures", static_cast<int>(ctls.size()) + 3, !global_flags().quiet);

  // Per controller: cycle, return map + fixed points, loop, LIM1-3 (for fig. 9).
  Table lims{{"index", "y_star_m", "LIM1", "LIM2", "LIM3", "asymmetric"}, {}};
  std::vector<LimResult> lim2(ctls.size());
  for (std::size_t i = 0; i < ctls.size(); ++i) {
    const Ctl& c = ctls[i];
    const double l0 = c.model->params().l0;
    save(data_file("cycle", c), hop_cycle_table(*c.model, *c.activation, c.y_star));
    save(data_file("returnmap", c),
         return_map_table(*c.model, *c.activation, l0 + 1e-4, c.y_star + 0.1, 300));
    save(data_file("fixedpoints", c),
         fixed_point_table(*c.model, *c.activation, l0 + 1e-4, c.y_star + 0.1, 300));
    save(data_file("loop", c), force_contraction_table(*c.model, *c.activation, c.y_star));
    std::vector<double> row = {static_cast<double>(i), c.y_star};
    for (int dim = 1; dim <= 3; ++dim) {
      LimOptions lo;
      lo.dimension = dim;
      lo.seed = args.seed;
      const LimResult r = compute_lim(*c.model, *c.activation, c.y_star, lo);
      row.push_back(r.ok ? r.lim : std::nan(""));
      if (dim == 2) lim2[i] = r;
    }
    row.push_back(c.controller == "asym" ? 1.0 : 0.0);
    lims.add(row);
    bar.step(c.controller + " " + c.system);
  }
  save("data/lim_projection.csv", lims);

  // Fig. 5: cycles (rows y, F, a; columns the six systems).
  std::ostringstream f5;
  f5 << "set multiplot layout 3,6 title 'Hopping cycle from the apex: y, F, a against t "
        "(solid symmetric a_S, dashed asymmetric a_H)'\nset grid\nset xtics 0.1\n";
  const char* rows5[3][2] = {{"2", "y [m]"}, {"($3/1000)", "F [kN]"}, {"4", "a [1]"}};
  for (auto& r : rows5) {
    for (const auto& [fl, fv] : paper_systems()) {
      const std::string sys = to_string(fl) + "-" + to_string(fv);
      f5 << "set title '" << sys << "' noenhanced\nset xlabel 't [s]'\nset ylabel '" << r[1]
         << "'\n"
         << "plot 'data/cycle_" << sys << "_sym.csv' every ::1 using 1:" << r[0]
         << " with lines lw 2 lc rgb '#1f77b4' notitle";
      if (std::filesystem::exists(args.out_dir + "/data/cycle_" + sys + "_asym.csv")) {
        f5 << ", 'data/cycle_" << sys << "_asym.csv' every ::1 using 1:" << r[0]
           << " with lines lw 2 dt 2 lc rgb '#d62728' notitle";
      }
      f5 << "\n";
    }
  }
  render_figure(args.out_dir, "fig5_cycles", f5.str(), 2100, 1000, render);

  // Fig. 6: return maps with fixed points; fig. 7: force-contraction loops.
  auto grid_figure = [&](const std::string& name, const std::string& title, const std::string& kind,
                         const std::string& xlabel, const std::string& ylabel, bool diagonal) {
    std::ostringstream b;
    b << "set multiplot layout 2,3 title '" << title << "'\nset grid\n";
    for (const auto& [fl, fv] : paper_systems()) {
      const std::string sys = to_string(fl) + "-" + to_string(fv);
      b << "set title '" << sys << "' noenhanced\nset xlabel '" << xlabel << "'\nset ylabel '"
        << ylabel << "'\nplot 'data/" << kind << "_" << sys
        << "_sym.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'a_S'";
      const bool asym =
          std::filesystem::exists(args.out_dir + "/data/" + kind + "_" + sys + "_asym.csv");
      if (asym)
        b << ", 'data/" << kind << "_" << sys
          << "_asym.csv' every ::1 using 1:2 with lines lw 2 dt 2 lc rgb '#d62728' title 'a_H'";
      if (diagonal) {
        b << ", x with lines lc rgb 'gray' notitle";
        for (const char* ctl : {"sym", "asym"}) {
          if (std::string(ctl) == "asym" && !asym) continue;
          const std::string fp = "'data/fixedpoints_" + sys + "_" + ctl + ".csv' every ::1";
          b << ", " << fp
            << " using 1:($3 > 0.5 ? $1 : 1/0) with points pt 7 ps 1.5 lc rgb 'blue' notitle"
            << ", " << fp
            << " using 1:($3 < 0.5 ? $1 : 1/0) with points pt 6 ps 1.5 lw 2 lc rgb 'red' notitle";
        }
      }
      b << "\n";
    }
    render_figure(args.out_dir, name, b.str(), 1500, 900, render);
  };
  grid_figure("fig6_return_maps",
              "Apex return maps (filled: stable, hollow: unstable fixed points)", "returnmap",
              "y_n [m]", "y_{n+1} [m]", true);
  grid_figure("fig7_force_contraction", "Force against contraction on the periodic orbit", "loop",
              "contraction l_0 - y [m]", "F [N]", false);
  bar.step("fig. 5-7");

  // Fig. 8: hysteresis shrinking over successive cycles (constant-linear, a_H if present).
  const Ctl* c8 = &ctls[0];
  for (const auto& c : ctls)
    if (c.system == "constant-linear" && c.controller == "asym") c8 = &c;
  save("data/hysteresis_above.csv",
       successive_loops_table(*c8->model, *c8->activation, c8->y_star + 0.04, 6));
  save("data/hysteresis_below.csv",
       successive_loops_table(*c8->model, *c8->activation, c8->y_star - 0.02, 6));
  std::ostringstream f8;
  f8 << "set multiplot layout 1,2 title 'Successive cycles from a perturbed apex, " << c8->system
     << " " << c8->controller
     << "' noenhanced\nset grid\nset xlabel 'contraction l_0 - y [m]'\nset ylabel 'F [N]'\n"
     << "set palette defined (1 '#d62728', 6 '#1f77b4')\nset cbrange [1:6]\nset cblabel 'hop'\n";
  for (const char* which : {"above", "below"}) {
    f8 << "set title 'start " << (std::string(which) == "above" ? "0.04 m above" : "0.02 m below")
       << " y*'\nplot 'data/hysteresis_" << which
       << ".csv' every ::1 using 2:3:1 with lines lw 2 palette notitle\n";
  }
  render_figure(args.out_dir, "fig8_hysteresis", f8.str(), 1300, 550, render);

  // Fig. 9: LIM hyperspheres projected on y.
  std::ostringstream f9;
  f9 << "set title 'LIM_1 (blue) and LIM_2 (red) projected on y around y* (x: controller; "
        "see data/lim_projection.csv)'\nset grid\nset ylabel 'y [m]'\nset xlabel 'controller "
        "index'\n"
        "set xtics 1\nplot 'data/lim_projection.csv' every ::1 using ($1-0.12):2:($2-$3):($2+$3) "
        "with yerrorbars lw 2 lc rgb '#1f77b4' title 'LIM_1', "
        "'' every ::1 using ($1+0.12):2:($2-$4):($2+$4) with yerrorbars lw 2 lc rgb '#d62728' "
        "title 'LIM_2', "
        "1.0 with lines dt 2 lc rgb 'black' title 'touch-down l_0'\n";
  render_figure(args.out_dir, "fig9_lim_projection", f9.str(), 1100, 600, render);
  std::ostringstream legend;
  for (std::size_t i = 0; i < ctls.size(); ++i)
    legend << i << ": " << ctls[i].controller << " " << ctls[i].system << "\n";
  write_text_file(args.out_dir + "/data/lim_projection_legend.txt", legend.str());
  bar.step("fig. 8-9");

  // Fig. 10: trajectories started inside and outside the LIM2 circle.
  std::ostringstream f10;
  f10 << "set multiplot layout 2,2 title 'Trajectories from inside (blue) and outside (red) the "
         "LIM_2 circle'\nset grid\n";
  int panels = 0;
  for (const auto& [sys, ctl] :
       {std::pair<std::string, std::string>{"linear-hill", "sym"}, {"hill-linear", "asym"}}) {
    std::size_t k = ctls.size();
    for (std::size_t i = 0; i < ctls.size(); ++i)
      if (ctls[i].system == sys && ctls[i].controller == ctl) k = i;
    if (k == ctls.size() || !lim2[k].ok || !lim2[k].has_diverging) continue;
    const Ctl& c = ctls[k];
    const LimPoint fp = lim2[k].fixed_point, out = lim2[k].closest_diverging;
    const LimPoint in{fp[0] + 0.9 * (out[0] - fp[0]), fp[1] + 0.9 * (out[1] - fp[1]), 0.0};
    HopStatus fate_in, fate_out;
    const std::string base = "data/lim2_" + sys + "_" + ctl;
    save(base + "_inside.csv",
         trajectory_table(*c.model, *c.activation, lim_state(in), 12, &fate_in));
    save(base + "_outside.csv",
         trajectory_table(*c.model, *c.activation, lim_state(out), 12, &fate_out));
    Table pts{{"y_m", "ta_s", "inside"}, {{in[0], in[1], 1.0}, {out[0], out[1], 0.0}}};
    save(base + "_starts.csv", pts);
    const double R = lim2[k].lim;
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
    ++panels;
  }
  if (panels > 0)
    render_figure(args.out_dir, "fig10_lim2_trajectories", f10.str(), 1300, 1000, render);
  bar.step("fig. 10");

  nlohmann::json manifest = {{"provenance", provenance({{"command", "hopper figures"}})},
                             {"seed", args.seed},
                             {"parameters", Parameters{}.to_json()},
                             {"activations_dir", args.activations_dir},
                             {"rendered", render},
                             {"data", written}};
  write_json_file(args.out_dir + "/manifest.json", manifest);
  if (global_flags().json) {
    print_json(manifest);
  } else {
    spdlog::info("figures {} in {} ({} data files)", render ? "rendered" : "scripted", args.out_dir,
                 written.size());
  }
  return 0;
}

const CommandRegistrar reg(
    "figures", "render the analogues of the paper's figures 5-10 (gnuplot PNG + SVG, CSV data)",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<FiguresArgs>();
      sub.add_option("--out-dir", args->out_dir, "folder for the figures")->capture_default_str();
      sub.add_option("--activations-dir", args->activations_dir,
                     "folder of the asymmetric baselines asym_<fl>-<fv>.json")
          ->capture_default_str();
      sub.add_flag("--no-render", args->no_render, "write data and scripts, do not run gnuplot");
      sub.add_option("--seed", args->seed, "seed of the LIM runs")->capture_default_str();
      return [args] { return run_figures(*args); };
    });

}  // namespace
}  // namespace hopper::cli
