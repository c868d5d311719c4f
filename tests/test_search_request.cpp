// The request of a profile search (experiments/search_request.hpp): its defaults are the
// library's, and every rule that decides what an input means refuses what it must, naming the
// input in the front end's spelling.
#include <gtest/gtest.h>

#include <string>

#include "hopper/common/errors.hpp"
#include "hopper/experiments/search_request.hpp"

namespace hopper {
namespace {

/// The message of the InputError `f` throws ("" if none).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string dashed(const std::string& key) {
  std::string s = "--" + key;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

TEST(SearchRequest, DefaultsAreTheLibrarysOptions) {
  const SearchRequest r;
  const GeneticSearchOptions o = r.ga_options(), d;
  EXPECT_EQ(o.to_json(), d.to_json());
  const ParetoOptions p = r.pareto_options(), pd;
  EXPECT_EQ(p.to_json(), pd.to_json());
  EXPECT_EQ(r.kind(), SearchKind::ga);
  SearchRequest with_csv;
  with_csv.pareto = "front.csv";
  EXPECT_EQ(with_csv.kind(), SearchKind::ga_and_front);
}

TEST(SearchRequest, TheFamilyIsParsedAndChecked) {
  SearchRequest r;
  r.family = "stimulation";
  r.pulses = 3;
  r.tau_act = 0.02;
  r.tau_deact = 0.07;
  const FamilyOptions f = r.ga_options().family;
  EXPECT_EQ(f.family, FamilyKind::stimulation);
  EXPECT_EQ(f.pulses, 3);
  EXPECT_EQ(f.dynamics.tau_act, 0.02);
  EXPECT_EQ(f.dynamics.tau_deact, 0.07);
  EXPECT_EQ(r.pareto_options().family.to_json(), f.to_json());  // the front shares it
  r.name = dashed;
  r.family = "spline";
  EXPECT_EQ(input_error([&] { r.ga_options(); }),
            "--family: 'spline' is not one of nodal, stimulation, bump");
  r.family = "nodal";
  r.window = 1e9;  // the table's range, before FamilyRequest's own check
  EXPECT_EQ(input_error([&] { r.ga_options(); }), "--window: must lie in [0.001, 100] (got 1e+09)");
  r.window = 0.5;
  r.seed = 4294967296;
  EXPECT_EQ(input_error([&] { r.ga_options(); }),
            "--seed: must lie in [0, 4294967295] (got 4294967296)");
}

TEST(SearchRequest, ObjectivesWeightsConstraintsAndSmoothness) {
  SearchRequest r;
  r.name = dashed;
  r.weights = "P_H=1";
  EXPECT_EQ(input_error([&] { r.ga_options(); }), "--weights needs the objective 'weighted'");
  r.objective = "weighted";
  r.weights.clear();
  EXPECT_EQ(input_error([&] { r.ga_options(); }),
            "--objective weighted needs --weights name=value,... (e.g. P_H=1,W_CE=-0.0005)");
  r.weights = "P_H=1,W_CE=-0.0005";
  EXPECT_EQ(r.ga_options().search.weights.at("W_CE"), -0.0005);
  r.objective = "distance";
  r.weights.clear();
  EXPECT_EQ(input_error([&] { r.ga_options(); }).rfind("--objective distance ", 0), 0u);
  r.objective = "P_H";
  r.constraints = {"TV_a<=3", "y_max >= 1.05"};
  r.smoothness = 0.1;
  const SearchSpec s = r.ga_options().search;
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_EQ(s.constraints[1].to_string(), "y_max>=1.05");
  EXPECT_EQ(s.smoothness, 0.1);
  // A front has several objectives: no smoothness term.
  EXPECT_EQ(input_error([&] { r.pareto_options(); }).rfind("--smoothness: ", 0), 0u);
  r.smoothness = -1;
  EXPECT_EQ(input_error([&] { r.ga_options(); }).rfind("--smoothness: ", 0), 0u);
  r.smoothness = 0;
  r.constraints = {"P_H>>1"};
  EXPECT_EQ(input_error([&] { r.ga_options(); }).rfind("--constraint: ", 0), 0u);
}

TEST(SearchRequest, ObjectivesMakeAFrontAndExcludeAnObjective) {
  SearchRequest r;
  r.name = dashed;
  r.objectives = "P_H,LIM2";
  EXPECT_EQ(r.kind(), SearchKind::ga);  // as the field's default: not named
  r.objectives_named = true;
  EXPECT_EQ(r.kind(), SearchKind::front);
  EXPECT_EQ(r.pareto_options().search.objectives.size(), 2u);
  r.objective_named = true;
  EXPECT_EQ(input_error([&] { r.kind(); }), "--objective and --objectives exclude each other");
  r.objectives = " ,";
  EXPECT_EQ(input_error([&] { r.pareto_options(); }),
            "--objectives: name two or more objectives, e.g. P_H,LIM2");
  r.objective_named = false;
  r.objectives = "P_H,LIM2";
  r.out = "a.json";
  EXPECT_EQ(input_error([&] { r.validate(r.kind()); }),
            "--out and --history need a single --objective (a front has no champion)");
}

TEST(SearchRequest, PythonsTablesAreTheTablesFields) {
  // hopper.ga: all but the front's fields and the CLI's files; hopper.pareto: the front's
  // and the shared ones, pareto_* without the prefix. Each field once, its member the table's.
  auto names = [](const FieldTable<SearchRequest>& t) {
    std::string all;
    for (const auto& f : t) all += std::string(" ") + f.name;
    return all + " ";
  };
  const std::string ga = names(SearchRequest::ga_fields());
  const std::string front = names(SearchRequest::pareto_fields());
  for (const char* n : {" objectives ", " pareto ", " history ", " out ", " pareto_population "})
    EXPECT_EQ(ga.find(n), std::string::npos) << n;
  for (const char* n : {" population ", " generations ", " algorithm ", " objectives ", " seed "})
    EXPECT_NE(front.find(n), std::string::npos) << n;
  for (const char* n : {" islands ", " objective ", " nlopt_evals ", " out "})
    EXPECT_EQ(front.find(n), std::string::npos) << n;
  const std::size_t all = SearchRequest::fields().size();
  EXPECT_EQ(SearchRequest::ga_fields().size(), all - 4 - 3);      // the front's, the files
  EXPECT_EQ(SearchRequest::pareto_fields().size(), all - 6 - 3);  // the GA's, the files
}

TEST(SearchRequest, TheFrontsAlgorithmAndPopulationNameTheirInputs) {
  SearchRequest r;
  r.pareto_algorithm = "foo";
  EXPECT_EQ(input_error([&] { r.pareto_options(); }),
            "pareto_algorithm: unknown multi-objective algorithm 'foo' (expected nsga2 or moead)");
  r.pareto_algorithm = "nsga2";
  r.pareto_population = 10;
  EXPECT_EQ(input_error([&] { r.pareto_options(); }).rfind("pareto_population: nsga2 ", 0), 0u);
  r.pareto_algorithm = "moead";
  EXPECT_EQ(r.pareto_options().population, 10);
  r.validate(SearchKind::ga);  // the GA does not look at the front's budget
  r.pareto_algorithm = "foo";
  EXPECT_NE(input_error([&] { r.validate(SearchKind::ga_and_front); }), "");
}

TEST(SearchRequest, ScreeningCountsAreThreeIntegersInRange) {
  EXPECT_EQ(parse_screening("").iterations, ScreeningOptions{}.iterations);
  EXPECT_EQ(parse_screening("10,20,30").iterations, (std::array<int, 3>{10, 20, 30}));
  EXPECT_EQ(input_error([] { parse_screening("1,2"); }), "three counts A,B,C are needed");
  EXPECT_EQ(input_error([] { parse_screening("1,x,3"); }), "'x' is not an integer");
  // 2^32 + 1 is refused as itself, not as the 1 it narrows to in an int.
  EXPECT_EQ(input_error([] { parse_screening("1,4294967297,1"); }),
            "counts must be integers in [1, 100000] (got 4294967297)");
  SearchRequest r;
  r.screen_iterations = "0,1,1";
  EXPECT_EQ(input_error([&] { r.ga_options(); }).rfind("screen_iterations: ", 0), 0u);
}

}  // namespace
}  // namespace hopper
