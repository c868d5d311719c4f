#pragma once
// Private to src/optim: the first-population seeds of the GA and the Pareto search, from the
// caller's parameter vectors (clipped to the family, or resampled when their length differs)
// and from known profiles projected on the family (SearchProblem::seeds_for); and the check
// of those starts that both searches' options make.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hopper/model/activation.hpp"
#include "hopper/optim/genetic_search.hpp"
#include "hopper/optim/search_problem.hpp"

namespace hopper::detail {

/// What check() of the GA and Pareto options says of their starts: "" when every parameter
/// vector fits a non-nodal family (nodal ones are resampled) and no seed profile is null.
inline std::string check_starts(const FamilyOptions& family,
                                const std::vector<std::vector<double>>& guesses,
                                const std::vector<std::shared_ptr<const Activation>>& profiles) {
  if (family.family != FamilyKind::nodal) {
    const std::size_t dim = make_family(family)->dimension();
    for (const auto& g : guesses) {
      if (g.size() != dim) {
        return "an initial guess has " + std::to_string(g.size()) + " parameters, the " +
               to_string(family.family) + " family " + std::to_string(dim);
      }
    }
  }
  for (const auto& p : profiles)
    if (!p) return "a seed profile is missing";
  return {};
}

inline std::vector<std::vector<double>> initial_seeds(
    const SearchProblem& problem, const std::vector<std::vector<double>>& guesses,
    const std::vector<std::shared_ptr<const Activation>>& profiles) {
  const ProfileFamily& family = problem.family();
  const std::size_t dim = family.dimension();
  std::vector<std::vector<double>> seeds;
  for (const auto& g : guesses)
    seeds.push_back(g.size() == dim ? family.clip(g) : resample_nodes(g, static_cast<int>(dim)));
  for (const auto& p : profiles)
    for (auto& x : problem.seeds_for(*p)) seeds.push_back(std::move(x));
  return seeds;
}

/// What the GA and the Pareto search build before their first generation: the family, the
/// problem both share (fitness, objectives, LIM screening) and the first-population seeds.
struct SearchStart {
  std::shared_ptr<const ProfileFamily> family;
  std::shared_ptr<const SearchProblem> problem;
  std::vector<std::vector<double>> seeds;
};

/// For GeneticSearchOptions and ParetoOptions (their family, search, fitness, screening,
/// initial_guesses and seed_profiles).
template <class SearchOptions>
SearchStart start_search(const HopperModel& model, const SearchOptions& opt) {
  SearchStart s;
  s.family = make_family(opt.family);
  s.problem = std::make_shared<const SearchProblem>(model, s.family, opt.search, opt.fitness,
                                                    opt.screening);
  s.seeds = initial_seeds(*s.problem, opt.initial_guesses, opt.seed_profiles);
  return s;
}

}  // namespace hopper::detail
