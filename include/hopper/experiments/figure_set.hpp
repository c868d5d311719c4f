#pragma once
// What `hopper figures` computes: the data behind the analogues of the paper's figures 5-10
// for the twelve paper controllers (a_S designed, a_H from the baseline files), or for a
// user's own profiles each beside the a_S of its system, with the perturbations and ranges
// the figures use. Rendering (gnuplot scripts) is the CLI's job;
// every table is named by the path it is written to, relative to the figure folder.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/analysis/lim.hpp"
#include "hopper/common/table.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/data_dirs.hpp"

namespace hopper {

struct FigureSetOptions {
  std::string activations_dir = local_data_dir(DataKind::activations);
  std::string fronts_dir =
      local_data_dir(DataKind::fronts);  ///< fig. 11: front_<fl>-<fv>.csv (fronts.hpp)
  std::uint64_t seed = 1;                ///< of the LIM runs (figures 9 and 10)
  /// Progress after each step (label, steps done, steps in all), for display only.
  std::function<void(const std::string&, int, int)> progress;
  /// Notes worth telling the user (a missing baseline).
  std::function<void(const std::string&)> note;
  /// A user's own controllers (label: what the figures call it, e.g. the file name). When
  /// given, figures 5-10 show each of them beside the a_S of its system (same parameters),
  /// instead of the paper's controllers, and fig. 11 is not drawn.
  std::vector<std::pair<std::string, Controller>> own;
};

/// The perturbations and ranges of the figures (the paper's choices where it states them).
struct FigurePolicy {
  static constexpr double return_map_low_rise = 1e-4;  ///< map from l0 + this [m] ...
  static constexpr double return_map_above = 0.1;      ///< ... to y* + this [m]
  static constexpr int return_map_points = 300;
  static constexpr double hysteresis_above = 0.04;  ///< fig. 8 starts at y* + this [m] ...
  static constexpr double hysteresis_below = 0.02;  ///< ... and at y* - this [m]
  static constexpr int hysteresis_hops = 6;
  /// Fig. 10: the inside start lies this fraction of the way to the closest diverging point.
  static constexpr double lim2_inside_fraction = 0.9;
  static constexpr int lim2_trajectory_hops = 12;
};

struct FigureController {
  std::string system;  ///< "fl-fv"
  /// In data file names: "sym" (a_S), "asym" (a_H), "robust" or "paper" (baseline files),
  /// "own<k>" (the k-th of FigureSetOptions::own)
  std::string controller;
  std::string label;  ///< what keys and tics call it: "a_S", "a_H", ..., a file name
  Controller ctl;
  double y_star = 0;  ///< its periodic orbit [m]
  bool full = true;   ///< in figures 6-10 too (sym and asym); robust and paper: 5 and 11 only

  /// An a_S ("sym", or "own<k>_sym" beside an own controller): told by the id, never by the
  /// label, which for an own controller is the user's file name.
  bool symmetric() const {
    const std::string suffix = "_sym";
    return controller == "sym" ||
           (controller.size() > suffix.size() &&
            controller.compare(controller.size() - suffix.size(), suffix.size(), suffix) == 0);
  }
};

/// One panel of the per-system figures (5, 6, 7): a system and its curves, in drawing order.
struct FigurePanel {
  std::string system;
  std::vector<const FigureController*> curves;
};

/// Fig. 10: a trajectory from inside and one from outside the LIM2 circle.
struct Lim2Panel {
  std::string system, controller;
  double lim2 = 0;
  LimPoint fixed_point{}, inside{}, outside{};
  HopStatus fate_inside = HopStatus::apex, fate_outside = HopStatus::apex;
  std::string data_prefix;  ///< "data/lim2_<system>_<controller>"
};

struct FigureSet {
  /// Table 2 order, a_S then a_H per system, then the robust_ and paper_ baselines present
  std::vector<FigureController> controllers;
  std::vector<std::pair<std::string, Table>> tables;  ///< relative path -> data, write order
  std::string hysteresis_label;  ///< "constant-linear asym" (fig. 8's controller)
  std::vector<Lim2Panel> lim2_panels;
  std::string lim_projection_legend;  ///< "index: label system" lines (fig. 9)
  /// Fig. 11 per system: "data/pareto_<system>_markers.csv" (P_H, LIM2, marker: 0 a_S, 1 asym,
  /// 2 robust, 3 paper-matched, 4 the paper's a_H from Table 2) and, where a front file exists,
  /// "data/pareto_<system>_front.csv" (P_H, LIM2 of its profiles, P_H descending).
  std::vector<std::string> pareto_systems;

  bool has_table(const std::string& path) const;
  /// Figures 5-7: one panel per system in Table 2 order (paper set), or one per own
  /// controller with the a_S of its system; `full_only` keeps the controllers of figs. 6-10.
  std::vector<FigurePanel> panels(bool full_only) const;
  bool own_profiles = false;  ///< drawn for FigureSetOptions::own
};

/// "data/<kind>_<system>_<controller>.csv"
std::string figure_data_path(const std::string& kind, const std::string& system,
                             const std::string& controller);

/// Computes every table of figures 5-11. Throws ComputationError if an a_S design fails.
FigureSet compute_figure_set(const FigureSetOptions& options);

}  // namespace hopper
