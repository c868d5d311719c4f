#pragma once
// Private to src/optim: the first-population seeds of the GA and the Pareto search, from the
// caller's parameter vectors (clipped to the family, or resampled when their length differs)
// and from known profiles projected on the family (SearchProblem::seeds_for).
#include <memory>
#include <utility>
#include <vector>

#include "hopper/model/activation.hpp"
#include "hopper/optim/genetic_search.hpp"
#include "hopper/optim/search_problem.hpp"

namespace hopper::detail {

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

}  // namespace hopper::detail
