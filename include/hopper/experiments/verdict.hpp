#pragma once
// "Does symmetry pay?": for each of the six systems, whether the symmetric controller a_S is
// dominated on height, robustness and energy (max P_H, max LIM2_verified, min W_CE) by a
// profile the tool can produce. Three sources of rivals are read or searched:
//   1. the members of the system's front (fronts.hpp: front_<fl>-<fv>/member_<k>.json),
//   2. the baseline files of the system (asym_, robust_, paper_),
//   3. a dominance search aimed at a_S: the GA maximising the worst relative improvement over
//      a_S on the three objectives (the `improvement` objective), seeded with 1 and 2, so the
//      verdict does not rest on how densely the front happens to be sampled.
// a_S is dominated when some rival is no worse on every objective and better on one; the best
// such rival (largest worst margin) is named. The hypervolume share is the part of the region
// dominated by all points (a_S, rivals) that a_S alone dominates (pagmo::hypervolume, reference
// point 10 % beyond the worst value of each objective): 1 means nothing improves on a_S, small
// values mean the rivals cover much more of the objective space.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/optim/genetic_search.hpp"

namespace hopper {

/// The three objectives of the verdict, in order, with their senses (max, max, min).
const std::vector<std::string>& verdict_objectives();

/// A profile's place in the objective space.
struct VerdictPoint {
  std::string label;    ///< "symmetric", "front member 3", "robust_hill-hill.json", ...
  std::string profile;  ///< the profile file (empty for a_S, which is designed)
  double P_H = 0, LIM2_verified = 0, W_CE = 0;
  bool stable = false;
};

/// The independent check of a domination before it is published: the rival reloaded from its
/// file, a_S designed afresh, both orbits found anew at rel_tol 1e-12 (P_H, W_CE), and the rival's
/// verified LIM2 compared with the distance of a_S's nearest confirmed failing start (an upper
/// bound of a_S's true LIM2), not with a_S's verified value (a lower one).
struct DominanceCheck {
  bool holds = false;
  double P_H_a_S = 0, P_H_rival = 0, W_CE_a_S = 0, W_CE_rival = 0;
  double a_S_LIM2_bound = 0, rival_LIM2_verified = 0;
  std::string note;
};
DominanceCheck confirm_dominance(const Controller& a_S, const Controller& rival);

struct SystemVerdict {
  std::string system;  ///< "fl-fv"
  VerdictPoint symmetric;
  std::vector<VerdictPoint> rivals;  ///< front members, baselines, the dominance champion
  bool a_S_dominated = false;
  std::optional<VerdictPoint> dominated_by;  ///< the rival with the largest worst margin
  /// dominated_by's margins over a_S: P_H and LIM2_verified gains, W_CE saving (natural units).
  double margin_P_H = 0, margin_LIM2_verified = 0, margin_W_CE = 0;
  double worst_relative_margin = 0;     ///< the dominance search's objective at dominated_by
  double hypervolume_share = 0;         ///< see above, in [0, 1]
  double dominance_search_best = 0;     ///< the dominance champion's worst relative improvement
  std::optional<DominanceCheck> check;  ///< of dominated_by (a_S_dominated only if it holds)
  std::string paper;                    ///< what the paper's Table 2 says for this system
  std::string message;                  ///< what went wrong, if anything (the rest still holds)
  double wall_time_s = 0;
};

struct VerdictOptions {
  Parameters parameters;
  std::string activations_dir = local_data_dir(DataKind::activations);  ///< baselines
  std::string fronts_dir = local_data_dir(DataKind::fronts);            ///< front members
  std::string out_dir = "results/verdict";  ///< dominance champions' profiles
  std::vector<std::string> systems;         ///< "fl-fv" subset; empty: all six
  GeneticSearchOptions dominance = default_dominance_search();
  std::function<void(const std::string& system, const GaProgress&)> progress;
  std::function<void(const std::string&)> note;
  /// 2 islands x 16 x 20 generations, 40 NLopt evaluations: the seeds do most of the work.
  static GeneticSearchOptions default_dominance_search();
};

/// The verdicts (Table 2 order); the dominance champions are written to
/// <out_dir>/dominance_<fl>-<fv>.json. Throws InputError for invalid options.
std::vector<SystemVerdict> compute_verdicts(const VerdictOptions& options);

/// results/verdict.json: per system the fields above, plus provenance.
nlohmann::json verdict_json(const std::vector<SystemVerdict>& verdicts,
                            const VerdictOptions& options);
/// results/verdict.md: one table row per system and a paragraph of what it means.
std::string verdict_markdown(const nlohmann::json& verdict);

}  // namespace hopper
