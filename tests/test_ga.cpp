// GA machinery: the hopping fitness (penalties, finiteness, thread safety), the genetic
// search (end to end with a reduced budget, determinism, progress, option checks), the
// nsga2 Pareto search and the CLI's input errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <thread>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/profile_io.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/optim/genetic_search.hpp"
#include "hopper/optim/hopping_fitness.hpp"
#include "hopper/optim/pareto_search.hpp"

namespace hopper {
namespace {

HopperModel constant_linear() {
  return HopperModel(Parameters{}, ForceLength::constant, ForceVelocity::linear);
}

/// A good controller for constant-linear found by an earlier GA run (P_H ~ 1.11).
std::vector<double> good_nodes() {
  return {0.2118, 0.2603, 0.2614, 0.1946, 0.6088, 0.8679, 1.0, 1.0, 1.0, 0.1590, 0.6749, 0.3854};
}

TEST(Fitness, FlatZeroProfileIsPenalised) {
  const HoppingFitness fit(constant_linear());
  const FitnessEvaluation e = fit.evaluate(std::vector<double>(12, 0.0));
  EXPECT_TRUE(std::isfinite(e.fitness));
  EXPECT_EQ(e.status, FitnessStatus::no_apex) << e.message;
  EXPECT_LT(e.fitness, 2 * kPenaltyBase);
  EXPECT_GE(e.fitness, 3 * kPenaltyBase);
}

TEST(Fitness, GoodProfileScoresItsStableOrbit) {
  const HopperModel model = constant_linear();
  const HoppingFitness fit(model);
  const FitnessEvaluation e = fit.evaluate(good_nodes());
  ASSERT_EQ(e.status, FitnessStatus::ok) << e.message;
  EXPECT_LT(std::abs(e.measures.floquet), 1.0);
  EXPECT_GT(e.fitness, 1.10);
  EXPECT_DOUBLE_EQ(e.fitness, e.measures.P_H);
  // Same value as the full analysis at the default (tighter) tolerances.
  const auto profile = fit.profile(good_nodes());
  const OrbitAnalysis an = analyze_orbit(model, *profile, e.measures.y_max);
  ASSERT_TRUE(an.ok()) << an.message;
  EXPECT_NEAR(an.measures.P_H, e.fitness, 1e-6);
  EXPECT_NEAR(an.measures.floquet, e.measures.floquet, 1e-4);
}

TEST(Fitness, PenaltiesAreOrderedBelowFeasibleScores) {
  const HoppingFitness fit(constant_linear());
  const double good = fit(good_nodes());
  const double flat = fit(std::vector<double>(12, 0.0));
  EXPECT_GT(good, kPenaltyBase);
  EXPECT_LT(flat, good);
  // Graded: a weak constant activation still falls but brakes better than none.
  const double weak = fit(std::vector<double>(12, 0.2));
  EXPECT_LE(flat, weak);
}

TEST(Fitness, NeverNaNAndNeverThrows) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  FitnessOptions fo;
  for (int what = 0; what < 3; ++what) {
    fo.measure_work = what >= 1;
    fo.measure_loop = what == 2;
    const HoppingFitness fit(model, 0.5, Interpolation::pchip, Extension::hold, fo);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    int feasible = 0;
    for (int k = 0; k < 40; ++k) {
      std::vector<double> x(12);
      for (double& v : x) v = u(rng);
      const FitnessEvaluation e = fit.evaluate(x);
      ASSERT_TRUE(std::isfinite(e.fitness)) << what;
      feasible += e.status == FitnessStatus::ok;
    }
    EXPECT_GT(feasible, 0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const auto& x : std::vector<std::vector<double>>{
             {nan, nan, nan}, {inf, -inf, 2.0, -3.0}, {0.5}, {}, std::vector<double>(12, 1.0)}) {
      const FitnessEvaluation e = fit.evaluate(x);
      EXPECT_TRUE(std::isfinite(e.fitness));
    }
  }
}

TEST(Fitness, RejectsStartHeightsAtOrBelowTheLegLength) {
  FitnessOptions fo;
  fo.start_rises = {0.0};
  EXPECT_THROW(HoppingFitness(constant_linear(), 0.5, Interpolation::pchip, Extension::hold, fo),
               InputError);
  fo.start_rises = {-0.1};
  EXPECT_THROW(HoppingFitness(constant_linear(), 0.5, Interpolation::pchip, Extension::hold, fo),
               InputError);
  EXPECT_THROW(HoppingFitness(constant_linear(), 0.0), InputError);
  EXPECT_THROW(ObjectiveSpec::parse("height"), InputError);
  EXPECT_THROW(parse_weights("P_H"), InputError);
  EXPECT_THROW(parse_weights("speed=1"), InputError);
  EXPECT_THROW(parse_weights("P_H=abc"), InputError);
}

TEST(Fitness, IsThreadSafe) {
  const HoppingFitness fit(constant_linear());
  std::vector<std::vector<double>> xs;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 24; ++k) {
    xs.emplace_back(12);
    for (double& v : xs.back()) v = u(rng);
  }
  std::vector<double> serial, a(xs.size()), b(xs.size());
  for (const auto& x : xs) serial.push_back(fit(x));
  std::thread t1([&] {
    for (std::size_t i = 0; i < xs.size(); ++i) a[i] = fit(xs[i]);
  });
  std::thread t2([&] {
    for (std::size_t i = xs.size(); i-- > 0;) b[i] = fit(xs[i]);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

GeneticSearchOptions small_budget() {
  GeneticSearchOptions o;
  o.population = 24;
  o.generations = 30;
  o.islands = 2;
  o.seed = 7;
  o.nlopt_max_evaluations = 200;
  return o;
}

// Floor 1.09: above the symmetric a_S of this system (P_H = 1.086, Table 2) and below what
// this budget reaches (~1.11; the default budget reaches ~1.112, the paper's a_H 1.109).
TEST(Ga, EndToEndReducedBudgetFindsStableHighHopper) {
  const HopperModel model = constant_linear();
  GeneticSearchOptions o = small_budget();
  int calls = 0, last_gen = 0;
  bool monotone = true;
  o.progress = [&](const GaProgress& p) {
    ++calls;
    monotone = monotone && p.generation == last_gen + 1 && std::isfinite(p.eta_s) && p.eta_s >= 0;
    last_gen = p.generation;
  };
  const GeneticSearchResult r = genetic_search(model, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.analysis.measures.stable());
  EXPECT_GT(r.analysis.measures.P_H, 1.09);
  EXPECT_NEAR(r.analysis.measures.P_H, r.fitness, 1e-6);
  EXPECT_GE(r.fitness, r.ga_fitness);  // refinement never loses the GA champion
  EXPECT_EQ(calls, o.generations);
  EXPECT_TRUE(monotone);
  ASSERT_EQ(r.history.size(), static_cast<std::size_t>(o.generations));
  for (std::size_t g = 1; g < r.history.size(); ++g) {
    EXPECT_GE(r.history[g].best_fitness, r.history[g - 1].best_fitness);  // elitist
  }
  ASSERT_EQ(r.champion_x.size(), 12u);
  for (double v : r.champion_x) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_GT(r.evaluations, o.population * o.islands * o.generations);
}

TEST(Ga, SameSeedGivesIdenticalChampionWhateverTheThreads) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::linear);
  GeneticSearchOptions o = small_budget();
  o.generations = 12;
  o.nlopt_max_evaluations = 60;
  o.threads = 2;
  const GeneticSearchResult a = genetic_search(model, o);
  const GeneticSearchResult b = genetic_search(model, o);
  o.threads = 1;
  const GeneticSearchResult c = genetic_search(model, o);
  EXPECT_EQ(a.champion_x, b.champion_x);
  EXPECT_EQ(a.champion_x, c.champion_x);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.fitness, c.fitness);
  EXPECT_EQ(a.analysis.measures.P_H, c.analysis.measures.P_H);
  for (std::size_t g = 0; g < a.history.size(); ++g) {
    EXPECT_EQ(a.history[g].best_fitness, c.history[g].best_fitness);
  }
  o.seed = 8;
  const GeneticSearchResult d = genetic_search(model, o);
  EXPECT_NE(a.champion_x, d.champion_x);
}

TEST(Ga, InvalidOptionsAreInputErrors) {
  const HopperModel model = constant_linear();
  auto expect_bad = [&](auto change) {
    GeneticSearchOptions o = small_budget();
    change(o);
    EXPECT_THROW(genetic_search(model, o), InputError);
  };
  expect_bad([](GeneticSearchOptions& o) { o.family.nodes = 1; });
  expect_bad([](GeneticSearchOptions& o) { o.family.window = 0; });
  expect_bad([](GeneticSearchOptions& o) { o.family.window = -0.5; });
  expect_bad([](GeneticSearchOptions& o) { o.population = 2; });
  expect_bad([](GeneticSearchOptions& o) { o.generations = 0; });
  expect_bad([](GeneticSearchOptions& o) { o.islands = 0; });
  expect_bad([](GeneticSearchOptions& o) { o.nlopt_algorithm = "LD_MMA"; });
  expect_bad([](GeneticSearchOptions& o) { o.nlopt_algorithm = "LN_NOPE"; });
}

TEST(Ga, InitialGuessIsKeptByElitism) {
  const HopperModel model = constant_linear();
  GeneticSearchOptions o = small_budget();
  o.generations = 3;
  o.islands = 1;
  o.nlopt_max_evaluations = 0;
  o.initial_guesses = {good_nodes()};
  const HoppingFitness fit(model);
  const GeneticSearchResult r = genetic_search(model, o);
  EXPECT_GE(r.ga_fitness, fit(good_nodes()));
}

TEST(Ga, ParetoFrontIsNonDominatedAndWritten) {
  const HopperModel model = constant_linear();
  ParetoOptions po;
  po.population = 16;
  po.generations = 8;
  po.seed = 5;
  const ParetoResult pr = pareto_search(model, po);
  ASSERT_FALSE(pr.front.empty());
  for (std::size_t i = 0; i < pr.front.size(); ++i) {
    const MeasureValues& v = pr.front[i].full.values;
    EXPECT_TRUE(pr.front[i].full.feasible);
    EXPECT_TRUE(is_asymptotically_stable(v.at("floquet")));
    if (i > 0) {
      EXPECT_GE(pr.front[i - 1].full.values.at("P_H"), v.at("P_H"));
    }
    for (std::size_t k = 0; k < pr.front.size(); ++k) {  // nobody dominates anybody
      const MeasureValues& w = pr.front[k].full.values;
      EXPECT_FALSE(w.at("P_H") >= v.at("P_H") && w.at("W_CE") <= v.at("W_CE") &&
                   (w.at("P_H") > v.at("P_H") || w.at("W_CE") < v.at("W_CE")));
    }
  }
  const std::string path = ::testing::TempDir() + "hopper_pareto_test.csv";
  write_pareto_csv(path, pr);
  std::ifstream in(path);
  std::string units, header;
  std::getline(in, units);
  std::getline(in, header);
  // One name per quantity: the measure keys of the JSON, units on the line before.
  EXPECT_EQ(units.rfind("# units: y_max=m, frequency=Hz, period=s, floquet=1, C_EL=1, W_CE=J,", 0),
            0u)
      << units;
  EXPECT_EQ(header.rfind("y_max,frequency,period,floquet,C_EL,W_CE,P_H,", 0), 0u) << header;
  EXPECT_NE(header.find("node_11"), std::string::npos);
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, static_cast<int>(pr.front.size()));
  std::remove(path.c_str());
  po.population = 10;
  EXPECT_THROW(pareto_search(model, po), InputError);
  EXPECT_THROW(write_pareto_csv("/nonexistent_dir_hopper/x.csv", pr), InputError);
}

#ifdef HOPPER_CLI_PATH
int run_cli(const std::string& args) {
  const std::string cmd = std::string(HOPPER_CLI_PATH) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Ga, CliRejectsBadInputWithExitTwo) {
  EXPECT_EQ(run_cli("ga --nodes 1"), 2);
  EXPECT_EQ(run_cli("ga --window 0"), 2);
  EXPECT_EQ(run_cli("ga --window -1"), 2);
  EXPECT_EQ(run_cli("ga --population 2"), 2);
  EXPECT_EQ(run_cli("ga --objective speed"), 2);
  EXPECT_EQ(run_cli("ga --objective weighted"), 2);
  EXPECT_EQ(run_cli("ga --weights P_H=1"), 2);
  EXPECT_EQ(run_cli("ga --interpolation cubic"), 2);
  EXPECT_EQ(run_cli("ga --fl spring"), 2);
  EXPECT_EQ(run_cli("ga --out /nonexistent_dir_hopper/a.json"), 2);
  EXPECT_EQ(run_cli("ga --pareto /nonexistent_dir_hopper/a.csv"), 2);
  EXPECT_EQ(run_cli("ga --pareto x.csv --pareto-population 10"), 2);
  // --out-dir creates a missing folder; one under a file cannot be (exit 2 before any search).
  EXPECT_EQ(run_cli("baselines --out-dir /dev/null/hopper_folder"), 2);
  EXPECT_EQ(run_cli("baselines --nodes 1"), 2);
}

TEST(Ga, CliSmallRunWritesALoadableProfile) {
  const std::string out = ::testing::TempDir() + "hopper_ga_cli.json";
  ASSERT_EQ(run_cli("-q ga --fl constant --fv linear --population 12 --generations 5 "
                    "--islands 1 --nlopt-evals 20 --seed 3 --out " +
                    out),
            0);
  const LoadedProfile f = read_profile_file(out);
  const HopperModel model = f.system.model();
  const auto act = activation_from_json(f.document["activation"], model);
  EXPECT_EQ(act->kind(), "nodal");
  ASSERT_TRUE(f.document.contains("orbit"));
  const double y = f.document["orbit"]["y_max"].get<double>();
  const OrbitAnalysis an = analyze_orbit(model, *act, y);
  ASSERT_TRUE(an.ok());
  EXPECT_NEAR(an.measures.P_H, f.document["orbit"]["P_H"].get<double>(), 1e-9);
  EXPECT_EQ(f.document["provenance"]["seed"], 3);
  std::remove(out.c_str());
}
#endif

}  // namespace
}  // namespace hopper
