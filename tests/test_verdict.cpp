// The verdict (verdict.hpp): a rival that beats a_S on all three objectives is named with the
// exact margins, but published only if it survives the independent check (a made-up front
// member does not); the committed dominator does survive it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "hopper/activation/profile_io.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/fronts.hpp"
#include "hopper/experiments/verdict.hpp"

namespace hopper {
namespace {

namespace fs = std::filesystem;

VerdictOptions tiny(const std::string& root) {
  VerdictOptions o;
  o.systems = {"hill-hill"};
  o.activations_dir = root + "/activations";  // empty: no baselines
  o.fronts_dir = root + "/fronts";
  o.out_dir = root + "/verdict";
  o.dominance.population = 4;
  o.dominance.generations = 1;
  o.dominance.islands = 1;
  o.dominance.nlopt_max_evaluations = 0;
  o.dominance.finalists = 1;
  fs::create_directories(o.activations_dir);
  fs::create_directories(o.fronts_dir);
  return o;
}

TEST(Verdict, NamesTheDominatingRivalWithItsMargins) {
  const std::string root = ::testing::TempDir() + "verdict_dominated";
  fs::remove_all(root);
  VerdictOptions o = tiny(root);
  // a_S first, on its own: its three values are the reference.
  std::vector<SystemVerdict> alone = compute_verdicts(o);
  ASSERT_EQ(alone.size(), 1u);
  const VerdictPoint a = alone[0].symmetric;
  ASSERT_TRUE(a.stable) << alone[0].message;
  EXPECT_NEAR(a.LIM2_verified, 0.1613, 0.002);  // Table 3 (verified), Hill-Hill a_S
  EXPECT_NEAR(a.P_H, 1.0423, 5e-4);             // Table 2
  // Whatever the tiny dominance search found: a rival better on all three is a domination.
  for (const VerdictPoint& r : alone[0].rivals) {
    if (r.stable && r.P_H > a.P_H && r.W_CE < a.W_CE && r.LIM2_verified > a.LIM2_verified &&
        !alone[0].check) {
      EXPECT_TRUE(alone[0].a_S_dominated) << r.label;
    }
  }
  EXPECT_EQ(alone[0].a_S_dominated, alone[0].dominated_by.has_value());
  if (alone[0].rivals.empty()) {
    EXPECT_DOUBLE_EQ(alone[0].hypervolume_share, 1.0);
  }

  // A front whose one member is better by 0.01, 0.01 and 10 J.
  const Controller sym = symmetric_controller({ForceLength::hill, ForceVelocity::hill, {}});
  const std::string member =
      front_member_path(o.fronts_dir, ForceLength::hill, ForceVelocity::hill, 0);
  fs::create_directories(fs::path(member).parent_path());
  save_profile(member, *sym.activation, sym.system);
  const std::string csv = front_path(o.fronts_dir, ForceLength::hill, ForceVelocity::hill);
  nlohmann::json manifest = {{"front",
                              {{{"P_H", a.P_H + 0.01},
                                {"LIM2_verified", a.LIM2_verified + 0.01},
                                {"W_CE", a.W_CE - 10},
                                {"stable", true},
                                {"profile", member}}}}};
  std::ofstream(csv.substr(0, csv.size() - 4) + ".json") << manifest.dump();
  const std::vector<SystemVerdict> v = compute_verdicts(o);
  ASSERT_EQ(v.size(), 1u);
  ASSERT_TRUE(v[0].dominated_by.has_value());
  ASSERT_TRUE(v[0].check.has_value());
  if (v[0].dominated_by->profile == member) {
    // The member is a_S itself with made-up values: the independent check must refuse it.
    EXPECT_NEAR(v[0].margin_P_H, 0.01, 1e-12);
    EXPECT_NEAR(v[0].margin_LIM2_verified, 0.01, 1e-12);
    EXPECT_NEAR(v[0].margin_W_CE, 10, 1e-9);
    EXPECT_FALSE(v[0].check->holds);
    EXPECT_FALSE(v[0].a_S_dominated);
    EXPECT_NE(v[0].message.find("not confirmed"), std::string::npos) << v[0].message;
    EXPECT_NEAR(v[0].check->P_H_rival, v[0].check->P_H_a_S, 1e-9);  // the same profile
  }
  EXPECT_GT(v[0].hypervolume_share, 0.0);
  EXPECT_LT(v[0].hypervolume_share, 1.0);
  const nlohmann::json doc = verdict_json(v, o);
  EXPECT_EQ(doc["systems"][0]["a_S_dominated"].get<bool>(), v[0].a_S_dominated);
  EXPECT_TRUE(doc["systems"][0].contains("independent_check"));
  EXPECT_NE(verdict_markdown(doc).find("| hill-hill |"), std::string::npos);
}

TEST(Verdict, TheCommittedDominatorSurvivesTheIndependentCheck) {
  // results/verdict/dominance_hill-hill.json, written by `hopper baselines --verdict`: its
  // orbit at rel_tol 1e-12 is higher and cheaper than a_S's, and its verified LIM2 exceeds the
  // distance of a_S's nearest failing start.
  const std::string path =
      std::string(HOPPER_SOURCE_DIR) + "/results/verdict/dominance_hill-hill.json";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not committed (no dominator found)";
  const SystemSpec system{ForceLength::hill, ForceVelocity::hill, {}};
  const Controller rival = controller_from_file(path, {}, system);
  const DominanceCheck d = confirm_dominance(symmetric_controller(system), rival);
  EXPECT_TRUE(d.holds) << d.note;
  EXPECT_NEAR(d.P_H_a_S, 1.0423, 5e-4);  // Table 2
  EXPECT_GT(d.P_H_rival, d.P_H_a_S);
  EXPECT_LT(d.W_CE_rival, d.W_CE_a_S);
  EXPECT_GT(d.rival_LIM2_verified, d.a_S_LIM2_bound);
}

}  // namespace
}  // namespace hopper
