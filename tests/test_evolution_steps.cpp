// The one generation loop of the GA and the Pareto search (src/optim/evolution_steps.hpp):
// which steps it takes, what it reports, and where an interrupt stops it.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "../src/optim/evolution_steps.hpp"

namespace hopper {
namespace {

struct Steps {
  std::vector<int> sizes, done_after;
  detail::StepReport operator()(int n, int done) {
    sizes.push_back(n);
    done_after.push_back(done);
    return {static_cast<double>(done), 10LL * done, 0.5 * done};
  }
};

TEST(EvolutionSteps, StepLengthDividesTheGenerations) {
  EXPECT_EQ(detail::step_length(200, 10), 10);
  EXPECT_EQ(detail::step_length(72, 10), 9);  // the largest divisor of 72 not above 10
  EXPECT_EQ(detail::step_length(7, 10), 7);   // at most the generations
  EXPECT_EQ(detail::step_length(13, 5), 1);   // a prime: one at a time
}

TEST(EvolutionSteps, TheGaShowsOneGenerationFirstThenStepsAndAShorterLastOne) {
  Steps s;
  std::vector<GaProgress> seen;
  const int done = detail::evolve_in_steps(
      12, 1, 5, Interrupt{}, [&](int n, int d) { return s(n, d); },
      [&](const GaProgress& p) { seen.push_back(p); });
  EXPECT_EQ(done, 12);
  EXPECT_EQ(s.sizes, (std::vector<int>{1, 5, 5, 1}));
  EXPECT_EQ(s.done_after, (std::vector<int>{1, 6, 11, 12}));
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[1].generation, 6);
  EXPECT_EQ(seen[1].generations, 12);
  EXPECT_EQ(seen[1].evaluations, 60);
  EXPECT_DOUBLE_EQ(seen[1].evaluations_per_s, 60 / 3.0);
  EXPECT_DOUBLE_EQ(seen[1].eta_s, 3.0 / 6 * 6);  // elapsed / done * remaining
  EXPECT_DOUBLE_EQ(seen.back().eta_s, 0.0);
}

TEST(EvolutionSteps, TheParetoSearchTakesEqualSteps) {
  Steps s;
  EXPECT_EQ(
      detail::evolve_in_steps(50, 10, 10, Interrupt{}, [&](int n, int d) { return s(n, d); }, {}),
      50);
  EXPECT_EQ(s.sizes, (std::vector<int>(5, 10)));
}

TEST(EvolutionSteps, AnInterruptStopsBeforeTheNextStep) {
  std::atomic<bool> stop{false};
  Interrupt interrupt;
  interrupt.flag = &stop;
  Steps s;
  const int done = detail::evolve_in_steps(20, 1, 4, interrupt,
                                           [&](int n, int d) {
                                             if (d >= 5)
                                               stop = true;  // requested during the second step
                                             return s(n, d);
                                           },
                                           {});
  EXPECT_EQ(done, 5);  // the step under way finishes; no further one starts
  EXPECT_EQ(s.sizes, (std::vector<int>{1, 4}));
  stop = true;
  Steps none;
  EXPECT_EQ(
      detail::evolve_in_steps(20, 1, 4, interrupt, [&](int n, int d) { return none(n, d); }, {}),
      0);
  EXPECT_TRUE(none.sizes.empty());
}

}  // namespace
}  // namespace hopper
