// `hopper compare` and `hopper figures` end to end through the command line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/experiments/data_dirs.hpp"

namespace fs = std::filesystem;
using namespace hopper;

namespace {

int run_cli(const std::string& args, std::string* out = nullptr, std::string* err = nullptr) {
  static int calls = 0;  // ctest runs tests in parallel processes: one file per call
  const std::string err_file = ::testing::TempDir() + "stderr_" + std::to_string(getpid()) + "_" +
                               std::to_string(++calls) + ".txt";
  const std::string cmd = std::string(HOPPER_CLI_PATH) + " " + args + " 2>" + err_file;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string text;
  std::array<char, 4096> buf;
  while (pipe && fgets(buf.data(), buf.size(), pipe)) text += buf.data();
  const int raw = pipe ? pclose(pipe) : -1;
  if (out) *out = text;
  if (err) {
    std::ifstream e(err_file);
    err->assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + name;
  fs::remove_all(d);
  return d;
}

const std::string kActivations = std::string(HOPPER_SOURCE_DIR) + "/results/activations";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

// The data folder of the pip-installed Python package (set at import by hopper/__init__.py)
// is looked up after ./results and before the install prefix and the source tree, and named
// by the help line only while it is set.
TEST(DataDirs, APackageDataDirComesAfterLocalResultsAndBeforeTheSourceTree) {
  const std::vector<std::string> before = data_dir_candidates(DataKind::activations);
  EXPECT_EQ(package_data_dir(), "");
  const std::string package = fresh_dir("package_data");
  fs::create_directories(package + "/activations");
  set_package_data_dir(package);
  EXPECT_EQ(package_data_dir(), package);
  const std::vector<std::string> with = data_dir_candidates(DataKind::activations);
  ASSERT_EQ(with.size(), before.size() + 1);
  const char* data = std::getenv("HOPPER_DATA");
  const std::size_t local = data && *data ? 1 : 0;
  EXPECT_EQ(with[local], "results/activations");
  EXPECT_EQ(with[local + 1], package + "/activations");
  EXPECT_EQ(with.back(), std::string(HOPPER_SOURCE_DIR) + "/results/activations");
  EXPECT_NE(data_lookup_help(DataKind::fronts).find(", " + package + "/fronts, "),
            std::string::npos);
  if (local == 0 && !fs::is_directory("results/activations")) {
    EXPECT_EQ(find_data_dir(DataKind::activations),
              fs::path(package + "/activations").lexically_normal().string());
  }
  set_package_data_dir("");
  EXPECT_EQ(data_dir_candidates(DataKind::activations), before);
  EXPECT_EQ(data_lookup_help(DataKind::fronts).find(package), std::string::npos);
}

TEST(CompareCli, TwoSystemsReducedBudgetWritesConsistentTables) {
  const std::string dir = fresh_dir("compare_two");
  std::string out, err;
  const int rc = run_cli(
      "compare --json --systems constant-linear,hill-hill --controllers sym,asym --lim-iterations "
      "60 "
      "--out-dir " +
          dir + " --activations-dir " + kActivations,
      &out, &err);
  ASSERT_EQ(rc, 0) << err;
  const auto doc = nlohmann::json::parse(out);
  ASSERT_EQ(doc["controllers"].size(), 4u);  // symmetric + asymmetric for two systems
  EXPECT_TRUE(doc["provenance"].contains("version"));
  EXPECT_EQ(doc["options"]["seed"].get<int>(), 1);

  // Files: the same content as stdout, a tidy CSV with 4 controllers x 21 measures (TV_a, a_max,
  // the verified LIM1-3 and the basin stabilities BS1-3, BS1-3_box added).
  for (const char* f : {"table2.md", "table2.csv", "table2.json"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    EXPECT_FALSE(fs::exists(dir + "/" + f + ".tmp")) << f;
  }
  std::ifstream csv(dir + "/table2.csv");
  std::string units, header;
  std::getline(csv, units);
  std::getline(csv, header);
  EXPECT_EQ(units.rfind("# units: rank=-, system=-,", 0), 0u) << units;
  EXPECT_EQ(header, "rank,system,controller,measure,value,paper,difference,limited_by_box");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 84);

  // Symmetric values equal the core analysis, and the paper columns are Table 2's.
  for (const auto& c : doc["controllers"]) {
    if (c["controller"] != "symmetric") continue;
    const bool cl = c["system"] == "constant-linear";
    const HopperModel model(Parameters{}, cl ? ForceLength::constant : ForceLength::hill,
                            cl ? ForceVelocity::linear : ForceVelocity::hill);
    const SymmetricDesign d = design_symmetric(model);
    const OrbitAnalysis an = analyze_orbit(model, *d.activation, d.y0);
    const auto& m = c["measures"];
    EXPECT_NEAR(m["y_max"]["value"].get<double>(), an.measures.y_max, 1e-12);
    EXPECT_NEAR(m["floquet"]["value"].get<double>(), an.measures.floquet, 1e-12);
    EXPECT_NEAR(m["W_CE"]["value"].get<double>(), an.measures.W_CE, 1e-9);
    EXPECT_NEAR(m["P_W"]["value"].get<double>(), an.measures.P_W, 1e-12);
    EXPECT_EQ(m["P_H"]["paper"].get<double>(), cl ? 1.086 : 1.042);
    EXPECT_NEAR(m["P_H"]["difference"].get<double>(), an.measures.P_H - (cl ? 1.086 : 1.042),
                1e-12);
    EXPECT_TRUE(m["LIM2"]["value"].is_number());
  }
  // Ranked by P_H, descending, within each system (Table 2 order: constant-linear first):
  // ranks restart at 1, as the scales of the systems differ.
  const std::vector<std::string> systems = {"constant-linear", "constant-linear", "hill-hill",
                                            "hill-hill"};
  double prev = 1e9;
  for (std::size_t i = 0; i < doc["controllers"].size(); ++i) {
    const auto& c = doc["controllers"][i];
    EXPECT_EQ(c["system"], systems[i]);
    EXPECT_EQ(c["rank"].get<int>(), static_cast<int>(i % 2) + 1);
    const double v = c["measures"]["P_H"]["value"].get<double>();
    if (i % 2 == 1) {
      EXPECT_LE(v, prev);
    }
    prev = v;
  }
}

TEST(CompareCli, RankAcrossGivesOneListOfAllSystems) {
  std::string out, err;
  ASSERT_EQ(run_cli("compare --json --systems constant-linear,hill-hill --controllers sym,asym "
                    "--no-lim --no-files --rank-across --activations-dir " +
                        kActivations,
                    &out, &err),
            0)
      << err;
  const auto doc = nlohmann::json::parse(out);
  ASSERT_EQ(doc["controllers"].size(), 4u);
  double prev = 1e9;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& c = doc["controllers"][i];
    EXPECT_EQ(c["rank"].get<int>(), static_cast<int>(i) + 1);
    const double v = c["measures"]["P_H"]["value"].get<double>();
    EXPECT_LE(v, prev);
    prev = v;
  }
}

TEST(CompareCli, BadInputIsRejectedBeforeAnythingIsWritten) {
  const std::string dir = fresh_dir("compare_bad");
  std::string err;
  EXPECT_EQ(run_cli("compare --rank-by speed --out-dir " + dir, nullptr, &err), 2);
  EXPECT_NE(err.find("unknown measure 'speed'"), std::string::npos) << err;
  EXPECT_EQ(run_cli("compare --only P_H,foo --out-dir " + dir, nullptr, &err), 2);
  EXPECT_NE(err.find("unknown measure 'foo'"), std::string::npos) << err;
  // A ranking or a column the run would not compute is refused, not silently dropped.
  EXPECT_EQ(run_cli("compare --rank-by LIM2 --no-lim --out-dir " + dir, nullptr, &err), 2);
  EXPECT_NE(err.find("--rank-by: ranking by LIM2 needs the LIMs"), std::string::npos) << err;
  EXPECT_EQ(run_cli("compare --only P_H,LIM2_verified --no-lim --out-dir " + dir, nullptr, &err),
            2);
  EXPECT_NE(err.find("--only: names LIM2_verified, which a run without LIM does not compute"),
            std::string::npos)
      << err;
  // A JSON profile records its system: --systems must select it.
  const std::string hill = kActivations + "/asym_hill-hill.json";
  EXPECT_EQ(run_cli("compare --no-lim --systems constant-linear --activation " + hill +
                        " --out-dir " + dir,
                    nullptr, &err),
            2);
  EXPECT_NE(err.find("records the system hill-hill, which the selected systems leave out"),
            std::string::npos)
      << err;
  EXPECT_EQ(run_cli("compare --systems quadratic-linear --out-dir " + dir, nullptr, &err), 2);
  EXPECT_EQ(run_cli("compare --activation /nonexistent.json --out-dir " + dir, nullptr, &err), 2);
  EXPECT_NE(err.find("cannot open profile file"), std::string::npos) << err;
  const std::string bad = ::testing::TempDir() + "malformed_profile.json";
  std::ofstream(bad) << "{\"format\": \"hopper-profile\", \"system\": 3}";
  EXPECT_EQ(run_cli("compare --activation " + bad + " --out-dir " + dir, nullptr, &err), 2);
  EXPECT_FALSE(fs::exists(dir + "/table2.csv"));
  // An output folder that cannot be created.
  EXPECT_EQ(run_cli("compare --no-lim --out-dir /proc/hopper-no-such/dir", nullptr, &err), 2);
  EXPECT_NE(err.find("--out-dir: output folder '/proc/hopper-no-such/dir' cannot be created or is "
                     "not writable"),
            std::string::npos)
      << err;
}

// A CSV holds a(t) only: it is scored on every selected system and ranked within each.
TEST(CompareCli, ACsvProfileIsScoredOnEachSelectedSystem) {
  const std::string plain = ::testing::TempDir() + "compare_each_system.csv";
  std::ofstream(plain) << "t_s,a\n0,0.2\n0.1,0.9\n0.2,0.2\n0.4,0.1\n";
  std::string out, err;
  ASSERT_EQ(run_cli("compare --json --no-files --no-lim --no-asymmetric --systems "
                    "hill-hill,constant-linear --activation " +
                        plain,
                    &out, &err),
            0)
      << err;
  const auto doc = nlohmann::json::parse(out);
  std::set<std::string> systems_of_file;
  for (const auto& c : doc["controllers"]) {
    if (c["controller"] == "compare_each_system.csv") systems_of_file.insert(c["system"]);
  }
  EXPECT_EQ(systems_of_file, (std::set<std::string>{"hill-hill", "constant-linear"})) << out;
}

TEST(CompareCli, ControllersSelectTheRobustAndPaperMatchedBaselines) {
  std::string out, err;
  ASSERT_EQ(run_cli("compare --json --no-files --no-lim --systems hill-hill --controllers "
                    "robust,paper --activations-dir " +
                        kActivations,
                    &out, &err),
            0)
      << err;
  const auto doc = nlohmann::json::parse(out);
  ASSERT_EQ(doc["controllers"].size(), 2u);
  for (const auto& c : doc["controllers"]) {
    const std::string kind = c["controller"] == "robust" ? "robust" : "paper";
    EXPECT_TRUE(kind == "robust" || c["controller"] == "paper-matched") << c["controller"];
    // The file records its orbit when it was generated; compare re-analyses it.
    std::ifstream f(kActivations + "/" + kind + "_hill-hill.json");
    const auto file = nlohmann::json::parse(f);
    const auto& m = c["measures"];
    EXPECT_NEAR(m["P_H"]["value"].get<double>(), file["orbit"]["P_H"].get<double>(), 1e-6);
    EXPECT_NEAR(m["TV_a"]["value"].get<double>(), file["orbit"]["TV_a"].get<double>(), 1e-9);
    EXPECT_EQ(m["P_H"]["paper"].get<double>(), 1.071);  // judged against Table 2's a_H column
  }
  EXPECT_EQ(run_cli("compare --no-files --controllers sym,bogus", nullptr, &err), 2);
  EXPECT_NE(err.find("unknown controller 'bogus' (known: sym asym robust paper)"),
            std::string::npos)
      << err;
}

// A user's own profile: figs. 5-10 beside the a_S of its system, no paper controllers and
// no fig. 11; the fixed point drawn is the one `analyze` finds (an independent route).
TEST(FiguresCli, OwnProfileIsDrawnBesideTheSymmetricControllerOfItsSystem) {
  const std::string dir = fresh_dir("figures_own");
  const std::string profile = kActivations + "/asym_hill-hill.json";
  std::string out, err;
  ASSERT_EQ(run_cli("figures -q --no-render --out-dir " + dir + " --activation " + profile, nullptr,
                    &err),
            0)
      << err;
  for (const char* kind : {"cycle", "returnmap", "fixedpoints", "loop"}) {
    EXPECT_TRUE(fs::exists(dir + "/data/" + kind + "_hill-hill_own0.csv")) << kind;
    EXPECT_TRUE(fs::exists(dir + "/data/" + kind + "_hill-hill_own0_sym.csv")) << kind;
  }
  EXPECT_FALSE(fs::exists(dir + "/data/cycle_constant-linear_sym.csv"));
  EXPECT_FALSE(fs::exists(dir + "/fig11_pareto.gp"));
  EXPECT_TRUE(fs::exists(dir + "/fig10_lim2_trajectories.gp"));
  const auto manifest = nlohmann::json::parse(read_text(dir + "/manifest.json"));
  EXPECT_EQ(manifest["profiles"][0]["file"], profile);
  EXPECT_EQ(read_text(dir + "/data/lim_projection_legend.txt"),
            "0: a_S hill-hill\n1: asym_hill-hill.json hill-hill\n");

  ASSERT_EQ(run_cli("analyze --json --activation " + profile, &out, &err), 0) << err;
  const double y_star = nlohmann::json::parse(out)["y_max"].get<double>();
  std::istringstream fixed(read_text(dir + "/data/fixedpoints_hill-hill_own0.csv"));
  std::string line;
  std::getline(fixed, line);  // units
  std::getline(fixed, line);  // header
  bool found = false;
  while (std::getline(fixed, line)) found |= std::abs(std::stod(line) - y_star) < 1e-8;
  EXPECT_TRUE(found) << "y* = " << y_star << " not among the drawn fixed points";

  // A profile with no periodic orbit has nothing to draw: a computation error, exit 1.
  const std::string flat = ::testing::TempDir() + "figures_flat.csv";
  std::ofstream(flat) << "t_s,a\n0,0\n0.5,0\n";
  EXPECT_EQ(run_cli("figures -q --no-render --out-dir " + dir + "_flat --activation " + flat,
                    nullptr, &err),
            1);
  EXPECT_NE(err.find("figures_flat.csv: no periodic orbit"), std::string::npos) << err;
}

TEST(FiguresCli, WritesDataAndNonEmptyImages) {
  const std::string dir = fresh_dir("figures");
  std::string err;
  ASSERT_EQ(
      run_cli("figures -q --out-dir " + dir + " --activations-dir " + kActivations, nullptr, &err),
      0)
      << err;
  EXPECT_GT(fs::file_size(dir + "/data/cycle_constant-linear_sym.csv"), 1000u);
  EXPECT_GT(fs::file_size(dir + "/data/returnmap_hill-hill_asym.csv"), 1000u);
  EXPECT_TRUE(fs::exists(dir + "/manifest.json"));
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gnuplot not installed";
  for (const char* fig : {"fig5_cycles", "fig6_return_maps", "fig7_force_contraction",
                          "fig8_hysteresis", "fig9_lim_projection", "fig10_lim2_trajectories"}) {
    for (const char* ext : {".png", ".svg"}) {
      const std::string f = dir + "/" + fig + ext;
      ASSERT_TRUE(fs::exists(f)) << f;
      EXPECT_GT(fs::file_size(f), 5000u) << f;
    }
  }
}
