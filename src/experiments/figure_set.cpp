#include "hopper/experiments/figure_set.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/figure_data.hpp"
#include "hopper/experiments/fronts.hpp"
#include "hopper/experiments/paper_reference.hpp"
#include "hopper/model/performance.hpp"

namespace hopper {

bool FigureSet::has_table(const std::string& path) const {
  for (const auto& t : tables)
    if (t.first == path) return true;
  return false;
}

std::string figure_data_path(const std::string& kind, const std::string& system,
                             const std::string& controller) {
  return "data/" + kind + "_" + system + "_" + controller + ".csv";
}

namespace {

/// The twelve controllers on their periodic orbits (a_H only where its file exists).
std::vector<FigureController> paper_controllers(const FigureSetOptions& options) {
  std::vector<FigureController> out;
  for (const PaperSystem& p : paper_table2()) {
    const SystemSpec system{p.fl, p.fv, Parameters{}};
    Controller sym = symmetric_controller(system);
    const std::string name = sym.model->name();
    out.push_back({name, "sym", "a_S", sym, sym.start_height});
    const std::string file = baseline_path(options.activations_dir, p.fl, p.fv);
    if (!std::filesystem::exists(file)) {
      if (options.note) {
        options.note(file +
                     " missing (run `hopper baselines`): figures show the symmetric "
                     "controller only");
      }
      continue;
    }
    Controller asym = baseline_controller(system, options.activations_dir);
    const FixedPoint fp = find_periodic_orbit(*asym.model, *asym.activation, asym.start_height);
    if (fp.ok()) out.push_back({name, "asym", "a_H", asym, fp.y});
  }
  // The robust and paper-matched baselines, after the twelve (figures 5 and 11 only).
  for (const PaperSystem& p : paper_table2()) {
    const SystemSpec system{p.fl, p.fv, Parameters{}};
    for (BaselineKind kind : {BaselineKind::robust, BaselineKind::paper}) {
      if (!std::filesystem::exists(baseline_path(options.activations_dir, p.fl, p.fv, kind))) {
        continue;
      }
      Controller c = baseline_controller(system, options.activations_dir, kind);
      const FixedPoint fp = find_periodic_orbit(*c.model, *c.activation, c.start_height);
      if (fp.ok()) {
        out.push_back({c.model->name(), to_string(kind),
                       kind == BaselineKind::robust ? "robust a_H" : "paper-matched a_H", c, fp.y,
                       false});
      }
    }
  }
  return out;
}

/// Each own controller after the a_S of its system (the same parameters): "own<k>_sym" and
/// "own<k>". A controller without a periodic orbit has no figures to show: an input error.
std::vector<FigureController> own_controllers(const FigureSetOptions& options) {
  std::vector<FigureController> out;
  for (std::size_t k = 0; k < options.own.size(); ++k) {
    const auto& [label, ctl] = options.own[k];
    const std::string id = "own" + std::to_string(k);
    const std::string name = ctl.model->name();
    Controller sym = symmetric_controller(ctl.system);
    out.push_back({name, id + "_sym", "a_S", sym, sym.start_height});
    const FixedPoint fp = find_periodic_orbit(*ctl.model, *ctl.activation, ctl.start_height);
    if (!fp.ok()) {
      throw ComputationError(label + ": " + fp.brief() + "; figures need a periodic orbit");
    }
    out.push_back({name, id, label, ctl, fp.y});
  }
  return out;
}

}  // namespace

std::vector<FigurePanel> FigureSet::panels(bool full_only) const {
  std::vector<FigurePanel> out;
  for (const FigureController& c : controllers) {
    if (full_only && !c.full) continue;
    // Paper set: one panel per system; own set: a new panel at each a_S.
    const bool starts_panel =
        own_profiles
            ? c.symmetric()
            : std::none_of(out.begin(), out.end(), [&](auto& p) { return p.system == c.system; });
    if (starts_panel) out.push_back({c.system, {}});
    for (FigurePanel& p : out)
      if (p.system == c.system && (!own_profiles || &p == &out.back())) p.curves.push_back(&c);
  }
  return out;
}

FigureSet compute_figure_set(const FigureSetOptions& options) {
  using P = FigurePolicy;
  FigureSet set;
  set.own_profiles = !options.own.empty();
  set.controllers = set.own_profiles ? own_controllers(options) : paper_controllers(options);
  auto save = [&](std::string path, Table t) {
    set.tables.emplace_back(std::move(path), std::move(t));
  };
  const int steps = static_cast<int>(set.controllers.size()) + 3;
  int done = 0;
  auto step = [&](const std::string& label) {
    if (options.progress) options.progress(label, ++done, steps);
  };

  // Per controller: cycle (fig. 5), return map + fixed points (fig. 6), loop (fig. 7), LIM1-3.
  Table lims{{"index", "y_star", "LIM1", "LIM2", "LIM3", "asymmetric"}, {}};  // not a_S: 1
  std::vector<LimResult> lim2(set.controllers.size());
  for (std::size_t i = 0; i < set.controllers.size(); ++i) {
    const FigureController& c = set.controllers[i];
    const HopperModel& model = *c.ctl.model;
    const Activation& act = *c.ctl.activation;
    const double lo = model.params().l0 + P::return_map_low_rise,
                 hi = c.y_star + P::return_map_above;
    save(figure_data_path("cycle", c.system, c.controller), hop_cycle_table(model, act, c.y_star));
    if (!c.full) {  // LIM2 for the markers of fig. 11
      LimOptions lo_opt;
      lo_opt.dimension = 2;
      lo_opt.seed = options.seed;
      lim2[i] = compute_lim(model, act, c.y_star, lo_opt);
      step(c.controller + " " + c.system);
      continue;
    }
    save(figure_data_path("returnmap", c.system, c.controller),
         return_map_table(model, act, lo, hi, P::return_map_points));
    save(figure_data_path("fixedpoints", c.system, c.controller),
         fixed_point_table(model, act, lo, hi, P::return_map_points));
    save(figure_data_path("loop", c.system, c.controller),
         force_contraction_table(model, act, c.y_star));
    std::vector<double> row = {static_cast<double>(i), c.y_star};
    for (int dim = 1; dim <= 3; ++dim) {
      LimOptions lo_opt;
      lo_opt.dimension = dim;
      lo_opt.seed = options.seed;
      const LimResult r = compute_lim(model, act, c.y_star, lo_opt);
      row.push_back(r.ok() ? r.lim : std::nan(""));
      if (dim == 2) lim2[i] = r;
    }
    row.push_back(c.symmetric() ? 0.0 : 1.0);
    lims.add(row);
    set.lim_projection_legend += std::to_string(i) + ": " + c.label + " " + c.system + "\n";
    step(c.controller + " " + c.system);
  }
  save("data/lim_projection.csv", lims);

  // Fig. 11: per system the front of P_H against LIM2_verified (colour: W_CE) with every
  // controller marked at its verified LIM2; the paper's a_H at its printed (DynIn) LIM2.
  for (const PaperSystem& p : paper_table2()) {
    if (set.own_profiles) break;
    const std::string name = p.name();
    Table markers{{"P_H", "LIM2_verified", "marker"}, {}};
    for (std::size_t i = 0; i < set.controllers.size(); ++i) {
      const FigureController& c = set.controllers[i];
      if (c.system != name) continue;
      VerifiedLimOptions vo;
      vo.lim.dimension = 2;
      const VerifiedLimResult v =
          compute_verified_lim(*c.ctl.model, *c.ctl.activation, c.y_star, vo);
      if (!v.ok()) continue;
      const double ph = performance_height(
          c.y_star, find_periodic_orbit(*c.ctl.model, *c.ctl.activation, c.y_star).period);
      const double marker = c.controller == "sym"      ? 0
                            : c.controller == "asym"   ? 1
                            : c.controller == "robust" ? 2
                                                       : 3;
      markers.add({ph, v.lim, marker});
    }
    markers.add({p.asymmetric.P_H, p.asymmetric.LIM2, 4});
    save("data/pareto_" + name + "_markers.csv", markers);
    const std::string front = front_path(options.fronts_dir, p.fl, p.fv);
    if (std::filesystem::exists(front)) {
      try {
        save("data/pareto_" + name + "_front.csv",
             read_front_columns(front, {"P_H", "LIM2_verified", "W_CE"}));
      } catch (const InputError& e) {  // a front written before the verified LIM
        if (options.note) options.note(std::string(e.what()) + ": fig. 11 shows markers only");
      }
    } else if (options.note) {
      options.note(front +
                   " missing (run `hopper baselines --fronts`): fig. 11 shows markers only");
    }
    set.pareto_systems.push_back(name);
  }
  step("fig. 11");

  // Fig. 8: hysteresis over successive cycles from a perturbed apex (constant-linear, a_H
  // if present, as the paper; the first own controller).
  const FigureController* c8 = &set.controllers.front();
  for (const auto& c : set.controllers) {
    if (set.own_profiles ? c.controller == "own0"
                         : c.system == "constant-linear" && c.controller == "asym")
      c8 = &c;
  }
  set.hysteresis_label = c8->label + " " + c8->system;
  save("data/hysteresis_above.csv",
       successive_loops_table(*c8->ctl.model, *c8->ctl.activation, c8->y_star + P::hysteresis_above,
                              P::hysteresis_hops));
  save("data/hysteresis_below.csv",
       successive_loops_table(*c8->ctl.model, *c8->ctl.activation, c8->y_star - P::hysteresis_below,
                              P::hysteresis_hops));
  step("fig. 8");

  // Fig. 10: trajectories from inside and outside the LIM2 circle (the paper's two cases; each
  // own controller).
  std::vector<std::pair<std::string, std::string>> fig10 = {{"linear-hill", "sym"},
                                                            {"hill-linear", "asym"}};
  if (set.own_profiles) {
    fig10.clear();
    for (std::size_t k = 0; k < options.own.size(); ++k)
      fig10.emplace_back(options.own[k].second.model->name(), "own" + std::to_string(k));
  }
  for (const auto& [system, controller] : fig10) {
    for (std::size_t k = 0; k < set.controllers.size(); ++k) {
      const FigureController& c = set.controllers[k];
      if (c.system != system || c.controller != controller) continue;
      if (!lim2[k].ok() || !lim2[k].has_diverging) continue;
      Lim2Panel panel;
      panel.system = system;
      panel.controller = c.label;
      panel.lim2 = lim2[k].lim;
      panel.fixed_point = lim2[k].fixed_point;
      panel.outside = lim2[k].closest_diverging;
      const double f = P::lim2_inside_fraction;
      panel.inside = {panel.fixed_point[0] + f * (panel.outside[0] - panel.fixed_point[0]),
                      panel.fixed_point[1] + f * (panel.outside[1] - panel.fixed_point[1]), 0.0};
      panel.data_prefix = "data/lim2_" + system + "_" + controller;
      const int hops = P::lim2_trajectory_hops;
      TrajectoryTable in =
          trajectory_table(*c.ctl.model, *c.ctl.activation, lim_state(panel.inside), hops);
      TrajectoryTable out =
          trajectory_table(*c.ctl.model, *c.ctl.activation, lim_state(panel.outside), hops);
      panel.fate_inside = in.fate;
      panel.fate_outside = out.fate;
      save(panel.data_prefix + "_inside.csv", std::move(in.table));
      save(panel.data_prefix + "_outside.csv", std::move(out.table));
      save(panel.data_prefix + "_starts.csv", Table{{"y", "ta", "inside"},
                                                    {{panel.inside[0], panel.inside[1], 1.0},
                                                     {panel.outside[0], panel.outside[1], 0.0}}});
      set.lim2_panels.push_back(panel);
    }
  }
  step("fig. 10");
  return set;
}

}  // namespace hopper
