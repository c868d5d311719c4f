#pragma once
// The one pagmo user-defined problem of the library (private to src/optim): a SearchProblem's
// candidates in minimised form, for the GA's sga islands (one objective) and the Pareto search's
// nsga2 / moead (several). The screening bound it reads is owned by the driver, which updates it
// between generations only, so evaluations never race with it and results stay deterministic.
#include <memory>
#include <pagmo/types.hpp>
#include <string>
#include <utility>

#include "hopper/common/interrupt.hpp"
#include "hopper/optim/search_problem.hpp"

namespace hopper::detail {

constexpr double kInterruptedValue = 1e30;  ///< minimised value of candidates after a stop

struct ProfileUdp {
  std::shared_ptr<const SearchProblem> problem;
  std::shared_ptr<const ScreeningBound> bound;  ///< may be null
  /// Once requested, candidates get the infeasible value at once, so a running generation ends
  /// quickly; the driver then stops with Termination::interrupted and discards it.
  Interrupt interrupt;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (!problem) return {0.0};
    if (interrupt.requested())
      return pagmo::vector_double(problem->objectives(), kInterruptedValue);
    return problem->evaluate(x, bound.get()).minimised;
  }
  pagmo::vector_double::size_type get_nobj() const { return problem ? problem->objectives() : 1; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    if (!problem) return {{0.0}, {1.0}};
    return problem->family().bounds();
  }
  std::string get_name() const {
    return problem ? "hopper " + problem->family().name() + " activation profile" : "hopper";
  }
};

}  // namespace hopper::detail
