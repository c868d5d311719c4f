// Objectives, constraints and the search problem shared by the GA and the Pareto search
// (issue 11): parsing, early-stopped screening LIMs, same seed -> identical front, a reduced
// robust search beating the P_H-only baseline's LIM2, and the command line's input errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/fronts.hpp"
#include "hopper/optim/hypervolume.hpp"
#include "hopper/optim/pareto_search.hpp"
#include "hopper/optim/search_problem.hpp"
#include "hopper/optim/search_spec.hpp"

namespace hopper {
namespace {

TEST(SearchSpec, ParsesObjectivesConstraintsAndWeights) {
  const auto objs = parse_objectives("P_H, LIM2,W_CE");
  ASSERT_EQ(objs.size(), 3u);
  EXPECT_EQ(objs[0].key, "P_H");
  EXPECT_EQ(objs[0].sense, Sense::maximise);
  EXPECT_EQ(objs[1].sense, Sense::maximise);
  EXPECT_EQ(objs[2].sense, Sense::minimise);
  EXPECT_EQ(ObjectiveSpec::parse("min:P_H").sense, Sense::minimise);
  EXPECT_EQ(ObjectiveSpec::parse("TV_a").sense, Sense::minimise);
  EXPECT_EQ(ObjectiveSpec::parse("abs_floquet").sense, Sense::minimise);
  const Constraint c = Constraint::parse(" P_H >= 1.07 ");
  EXPECT_EQ(c.key, "P_H");
  EXPECT_TRUE(c.at_least);
  EXPECT_DOUBLE_EQ(c.bound, 1.07);
  EXPECT_DOUBLE_EQ(c.violation(1.08), 0.0);
  EXPECT_NEAR(c.violation(1.0593), 0.0107 / 1.07, 1e-12);
  const Constraint t = Constraint::parse("TV_a<=2.2");
  EXPECT_FALSE(t.at_least);
  EXPECT_GT(t.violation(2.3), 0.0);
  EXPECT_EQ(parse_weights("P_H=1,W_CE=-0.001").at("W_CE"), -0.001);
  for (const char* bad : {"P_H>1.07", "speed>=1", "P_H>=abc", ">=1", "P_H>=", "LIM4<=2"}) {
    EXPECT_THROW(Constraint::parse(bad), InputError) << bad;
  }
  for (const char* bad : {"", "P_H,,LIM2", "P_H,P_H", "speed", "max:"}) {
    EXPECT_THROW(parse_objectives(bad), InputError) << bad;
  }
  SearchSpec s;
  s.objectives = {ObjectiveSpec::parse("weighted")};
  EXPECT_THROW(s.validate(), InputError);  // weights missing
  s.weights = {{"P_H", 1.0}, {"LIM2", 0.5}};
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.needed_keys(), (std::set<std::string>{"P_H", "LIM2"}));
  EXPECT_DOUBLE_EQ(objective_value(s.objectives[0], s, {{"P_H", 1.0}, {"LIM2", 0.2}}), 1.1);
}

TEST(SearchSpec, ImprovementIsTheWorstRelativeGainOverTheReference) {
  SearchSpec s;
  s.objectives = {ObjectiveSpec::parse("improvement")};
  EXPECT_EQ(s.objectives[0].sense, Sense::maximise);
  EXPECT_THROW(s.validate(), InputError);  // no reference
  s.reference = {{"P_H", 1.0}, {"W_CE", 200.0}, {"LIM2_verified", 0.1}};
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.needed_keys(), (std::set<std::string>{"P_H", "W_CE", "LIM2_verified"}));
  // Gains 5 %, 5 % (W_CE is minimised: 190 J saves 5 %) and 20 %: the worst is 5 %.
  EXPECT_NEAR(
      objective_value(s.objectives[0], s, {{"P_H", 1.05}, {"W_CE", 190}, {"LIM2_verified", 0.12}}),
      0.05, 1e-12);
  // 210 J costs 5 % more work: dominated on W_CE, so the objective is negative.
  EXPECT_NEAR(
      objective_value(s.objectives[0], s, {{"P_H", 1.05}, {"W_CE", 210}, {"LIM2_verified", 0.12}}),
      -0.05, 1e-12);
  EXPECT_THROW(objective_value(s.objectives[0], s, {{"P_H", 1.05}}), InputError);
  s.reference["P_H"] = 0;
  EXPECT_THROW(s.validate(), InputError);
}

TEST(Hypervolume, MatchesTheUnionOfBoxesByHand) {
  // Boxes [0,1]x[.5,1]x[.5,1] and [.5,1]x[0,1]x[.5,1]: 0.25 each, overlapping in 0.125.
  EXPECT_NEAR(dominated_hypervolume({{0, 0.5, 0.5}, {0.5, 0, 0.5}}, {1, 1, 1}), 0.375, 1e-12);
  EXPECT_NEAR(dominated_hypervolume({{0.5, 0, 0.5}}, {1, 1, 1}), 0.25, 1e-12);
  EXPECT_THROW(dominated_hypervolume({{1.5, 0, 0}}, {1, 1, 1}), InputError);
}

TEST(SearchProblem, ScreeningLimIsAnEarlyStoppedUpperBound) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  const Controller sym = symmetric_controller({ForceLength::hill, ForceVelocity::hill, {}});
  SearchSpec spec;
  spec.objectives = {ObjectiveSpec::parse("P_H")};
  spec.constraints = {Constraint::parse("LIM2>=0.5")};  // far above what it reaches
  const SearchProblem p(model, make_family(FamilyOptions{}), spec);
  const Candidate full = p.finalise(*sym.activation);
  ASSERT_EQ(full.status, FitnessStatus::ok) << full.message;
  EXPECT_NEAR(full.values.at("LIM2"), 0.1616, 0.002);  // Table 2, symmetric hill-hill
  EXPECT_FALSE(full.feasible);
  const auto x = p.family().project(*sym.activation);
  const Candidate c = p.evaluate(x);
  ASSERT_EQ(c.status, FitnessStatus::ok) << c.message;
  EXPECT_TRUE(c.lim_stopped_early);
  // Stopped at the constraint, the screen records the bound it proved, not 0: below the
  // constraint, and at or above the full value (the screen's trajectories are the full run's).
  EXPECT_LT(c.values.at("LIM2"), 0.5);
  EXPECT_GE(c.values.at("LIM2") + 1e-9, full.values.at("LIM2"));
  EXPECT_FALSE(c.feasible);
  EXPECT_GT(c.minimised.front(), 1e6);  // infeasible: above every feasible value
  spec.constraints = {Constraint::parse("LIM2>=0.01")};
  const SearchProblem q(model, make_family(FamilyOptions{}), spec);
  const Candidate f = q.evaluate(x);
  EXPECT_TRUE(f.feasible);
  EXPECT_FALSE(f.lim_stopped_early);
  EXPECT_DOUBLE_EQ(f.score(), f.values.at("P_H"));
  EXPECT_GE(f.values.at("LIM2") + 1e-9, q.finalise(x).values.at("LIM2"));  // screening >= full
}

ParetoOptions small_front() {
  ParetoOptions po;
  po.population = 16;
  po.generations = 6;
  po.seed = 11;
  po.search.objectives = parse_objectives("P_H,LIM2");
  po.screening.iterations = {30, 60, 60};
  return po;
}

TEST(Pareto, SameSeedGivesAnIdenticalFront) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  ParetoOptions po = small_front();
  const ParetoResult a = pareto_search(model, po);
  const ParetoResult b = pareto_search(model, po);
  ASSERT_FALSE(a.front.empty()) << a.message;
  EXPECT_EQ(pareto_csv(a), pareto_csv(b));
  po.parallel = false;  // serial evaluation: the same front
  po.threads = 1;
  EXPECT_EQ(pareto_csv(pareto_search(model, po)), pareto_csv(a));
  const std::string csv = pareto_csv(a);
  EXPECT_NE(
      csv.find("LIM2,LIM3,LIM1_verified,LIM2_verified,LIM3_verified,stable,feasible,seeded,node_0"),
      std::string::npos)
      << csv;
  for (const auto& p : a.front) {
    EXPECT_TRUE(p.full.feasible);
    EXPECT_TRUE(p.full.full_lim);
  }
}

TEST(Pareto, SameSeedGivesAnIdenticalThreeObjectiveVerifiedFront) {
  // The fronts of `hopper baselines --fronts` (max P_H, max LIM2_verified, min W_CE), reduced.
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  ParetoOptions po = FrontSetOptions::default_front_options();
  po.population = 8;
  po.generations = 3;
  po.seed = 5;
  const ParetoResult a = pareto_search(model, po);
  ASSERT_FALSE(a.front.empty()) << a.message;
  EXPECT_EQ(pareto_csv(a), pareto_csv(pareto_search(model, po)));
  for (const auto& p : a.front) {
    ASSERT_TRUE(p.full.values.count("LIM2_verified"));
    EXPECT_GT(p.full.values.at("LIM2_verified"), 0.0);
    EXPECT_GT(p.full.values.at("W_CE"), 0.0);
  }
}

TEST(Baselines, ReducedRobustSearchBeatsThePhOnlyBaselinesVerifiedLim2) {
  // hill-hill: the robust bars are P_H >= 1.066 and TV_a <= 2.2; the objective is the verified
  // LIM2, which even a reduced search lifts above the P_H-only baseline's (~0.04).
  const PaperSystem paper = *paper_system(ForceLength::hill, ForceVelocity::hill);
  const SystemSpec system{paper.fl, paper.fv, Parameters{}};
  const std::string dir = std::string(HOPPER_SOURCE_DIR) + "/results/activations";
  const Controller asym = baseline_controller(system, dir, BaselineKind::asym);
  GeneticSearchOptions o = baseline_budget(BaselineKind::robust);
  o.population = 16;
  o.generations = 12;
  o.nlopt_max_evaluations = 40;
  o.finalists = 3;
  o.seed = 3;
  o = baseline_search(BaselineKind::robust, paper, o);
  o.seed_profiles = {asym.activation, symmetric_controller(system).activation};
  const GeneticSearchResult r = genetic_search(system.model(), o);
  ASSERT_TRUE(r.ok()) << r.message;
  const MeasureValues& v = r.final.values;
  VerifiedLimOptions vo;
  vo.lim.dimension = 2;
  const FixedPoint fp = find_periodic_orbit(*asym.model, *asym.activation, asym.start_height);
  const VerifiedLimResult asym_v = compute_verified_lim(*asym.model, *asym.activation, fp.y, vo);
  ASSERT_TRUE(asym_v.ok()) << asym_v.message;
  EXPECT_GT(v.at("LIM2_verified"), asym_v.lim);
  EXPECT_GE(v.at("P_H"), robust_bars(paper).P_H_min);
  EXPECT_LE(v.at("TV_a"), 2.2);
  EXPECT_TRUE(check_baseline(BaselineKind::robust, paper, v, asym_v.lim).ok);
}

TEST(Pareto, ReducedHillHillFrontBeatsTheSymmetricControllerOnBoth) {
  // Issue 11 acceptance at a reduced budget: the P_H-LIM2 front of Hill-Hill, seeded as the CLI
  // does (a_S and the P_H-only a_H), holds >= 10 profiles, and a profile the search found (not
  // a seed) is at least as good as a_S on both: Table 2 gives a_S P_H 1.042, LIM2 0.1616.
  const PaperSystem paper = *paper_system(ForceLength::hill, ForceVelocity::hill);
  const SystemSpec system{paper.fl, paper.fv, Parameters{}};
  const std::string dir = std::string(HOPPER_SOURCE_DIR) + "/results/activations";
  ParetoOptions po;
  po.population = 24;
  po.generations = 16;
  po.search.objectives = parse_objectives("P_H,LIM2");
  po.seed_profiles = {symmetric_controller(system).activation,
                      baseline_controller(system, dir, BaselineKind::asym).activation};
  const ParetoResult r = pareto_search(system.model(), po);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.front.size(), 10u);
  bool beats = false;
  for (const auto& p : r.front) {
    beats = beats || (!p.seeded && p.full.values.at("P_H") >= 1.0423 &&
                      p.full.values.at("LIM2") >= paper.symmetric.LIM2);
  }
  EXPECT_TRUE(beats) << pareto_csv(r);
}

#ifdef HOPPER_CLI_PATH
struct CliRun {
  int status = -1;
  std::string err;
};
CliRun run_cli(const std::string& args) {
  static int calls = 0;
  const std::string err = ::testing::TempDir() + "search_err_" + std::to_string(getpid()) + "_" +
                          std::to_string(++calls) + ".txt";
  const int raw =
      std::system((std::string(HOPPER_CLI_PATH) + " " + args + " > /dev/null 2>" + err).c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  FILE* f = std::fopen(err.c_str(), "r");
  if (f) {
    std::array<char, 512> buf;
    while (std::fgets(buf.data(), buf.size(), f)) r.err += buf.data();
    std::fclose(f);
  }
  std::remove(err.c_str());
  return r;
}

TEST(SearchCli, BadObjectivesAndConstraintsExitTwoWithOneClearLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"ga --constraint 'P_H>1.07'", "--constraint: constraint 'P_H>1.07' is not KEY>=VALUE"},
      {"ga --constraint 'speed>=1'", "--constraint: unknown measure 'speed'"},
      {"ga --constraint 'TV_a<=x'", "'x' is not a finite number"},
      {"ga --objective LIM4", "--objective: unknown measure 'LIM4'"},
      {"ga --objectives P_H,height", "--objectives: unknown measure 'height'"},
      {"ga --objectives P_H", "at least two objectives"},
      {"ga --objectives P_H,LIM2 --objective LIM2", "exclude each other"},
      {"ga --family spline", "--family: 'spline' is not one of nodal, stimulation, bump"},
      {"ga --screen-iterations 10,20", "three counts"},
      {"baselines --robust --match-paper", "exclude each other"},
      {"baselines --fronts --robust", "exclude each other"},
      {"baselines --robust --systems hill-spring", "--systems"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run_cli("-q " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
}
#endif

}  // namespace
}  // namespace hopper
