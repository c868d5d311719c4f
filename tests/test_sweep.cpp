// Sweeps, their distribution (threads, MPI ranks, shards + merge, resume) and the
// continuation of periodic orbits, checked against independent truths: the single-process
// run, the analysis commands at the same parameters, a brute-force return-map scan on both
// sides of a fold, the exact Fmax/m scaling of the dynamics, and finite differences of P.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/return_map.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/continuation.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/scheduler.hpp"
#include "hopper/experiments/sweep.hpp"
#include "hopper/experiments/sweep_store.hpp"

namespace {

using namespace hopper;

struct RunResult {
  int status;
  std::string out, err;
};

RunResult run_command(const std::string& cmd_line) {
  static int calls = 0;
  const std::string err_file = ::testing::TempDir() + "sweep_stderr_" + std::to_string(getpid()) +
                               "_" + std::to_string(++calls) + ".txt";
  RunResult r{-1, "", ""};
  FILE* pipe = popen((cmd_line + " 2>" + err_file).c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  return r;
}

RunResult run_hopper(const std::string& args) {
  return run_command(std::string(HOPPER_CLI_PATH) + " " + args);
}

nlohmann::json run_hopper_json(const std::string& args) {
  const RunResult r = run_hopper("--json -q " + args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return nlohmann::json::parse(r.out);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "sweep_" + std::to_string(getpid()) + "_" + name;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == '#') continue;  // the units line
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

void expect_input_error(const std::string& args, const std::string& part) {
  const RunResult r = run_hopper(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
}

const std::string kGrid = "--grid Fmax=2000:3000:3 --grid m=75:85:2";

}  // namespace

TEST(SweepGrid, AxesParseAndIndexRowMajor) {
  const GridAxis a = GridAxis::parse("Fmax=1500:3000:31");
  EXPECT_EQ(a.name, "Fmax");
  EXPECT_EQ(a.points, 31);
  EXPECT_DOUBLE_EQ(a.value(0), 1500);
  EXPECT_DOUBLE_EQ(a.value(30), 3000);
  EXPECT_DOUBLE_EQ(a.value(10), 2000);
  SweepOptions o;
  o.axes = {GridAxis::parse("Fmax=1:3:3"), GridAxis::parse("m=10:20:2")};
  EXPECT_EQ(o.size(), 6u);
  EXPECT_EQ(o.values(0), (std::vector<double>{1, 10}));
  EXPECT_EQ(o.values(1), (std::vector<double>{1, 20}));
  EXPECT_EQ(o.values(5), (std::vector<double>{3, 20}));
  EXPECT_THROW(GridAxis::parse("Fmax=1:2"), InputError);
  EXPECT_THROW(Shard::parse("2/2"), InputError);
  const Shard s = Shard::parse("1/3");
  EXPECT_EQ(shard_items(7, s), (std::vector<std::size_t>{1, 4}));
}

TEST(SweepCli, BadInputExitsTwoWithOneLine) {
  const std::string out = " --out " + temp("bad.csv");
  expect_input_error("sweep --grid nope=1:2:3" + out, "unknown parameter 'nope'");
  expect_input_error("sweep --grid Fmax=3000:1500:5" + out, "lo must be below hi");
  expect_input_error("sweep --grid Fmax=1500:3000:1" + out, "at least 2 points");
  expect_input_error("sweep --grid Fmax=1:2:1001 --grid m=1:2:1001" + out,
                     "--yes: the grid has 1002001 points (more than 1000000): set it to run them");
  expect_input_error("sweep --grid Fmax=1500:3000:3 --shard 3/3" + out, "out of range");
  expect_input_error("continue --vary nope", "unknown parameter 'nope'");
  expect_input_error("continue --vary Fmax --from 3000 --to 2000", "from < to");
}

TEST(SweepCli, ValuesEqualTheAnalysisCommandsAtThreeGridPoints) {
  const std::string csv = temp("values.csv");
  const RunResult r = run_hopper("-q sweep " + kGrid + " --out " + csv + " --threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = csv_rows(read_file(csv));
  const auto& h = rows[0];
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  ASSERT_EQ(rows.size(), 13u);  // 6 points x (stable + unstable orbit) + header
  int checked = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const std::string point = row[col("point")];
    if (point != "0" && point != "3" && point != "5") continue;
    const std::string params = " --param Fmax=" + row[col("Fmax")] + " --param m=" + row[col("m")];
    if (row[col("stable")] == "1") {
      const auto j = run_hopper_json("symmetric" + params);
      for (const char* key :
           {"y_max", "frequency", "floquet", "C_EL", "W_CE", "P_H", "P_W", "kappa", "y0"})
        EXPECT_NEAR(std::stod(row[col(key)]), j[key].get<double>(),
                    1e-12 * std::max(1.0, std::abs(j[key].get<double>())))
            << key << " at point " << point;
    } else {  // the unstable orbit of the same a_S, analysed from its height
      const std::string profile = temp("aS_" + point + ".json");
      ASSERT_EQ(run_hopper("-q symmetric" + params + " --out " + profile).status, 0);
      const auto j =
          run_hopper_json("analyze --activation " + profile + " --y0 " + row[col("y_star")]);
      for (const char* key : {"y_max", "frequency", "floquet", "W_CE", "P_H", "P_W"})
        EXPECT_NEAR(std::stod(row[col(key)]), j[key].get<double>(),
                    1e-9 * std::max(1.0, std::abs(j[key].get<double>())))
            << key << " at point " << point;
      EXPECT_FALSE(j["stable"].get<bool>());
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

TEST(SweepCli, MpiTwoRanksGiveTheSameRowsAsOneProcess) {
#ifndef HOPPER_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  const std::string one = temp("one.csv"), two = temp("two.csv");
  ASSERT_EQ(run_hopper("-q sweep " + kGrid + " --threads 1 --out " + one).status, 0);
  const RunResult r =
      run_command(std::string(HOPPER_MPIEXEC) + " -np 2 --oversubscribe --allow-run-as-root " +
                  HOPPER_CLI_PATH + " --json -q sweep " + kGrid + " --out " + two);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["scheduler"], "mpi (2 ranks)");
  EXPECT_EQ(read_file(one), read_file(two));
  EXPECT_GT(read_file(one).size(), 500u);
#endif
}

TEST(SweepCli, MpiBasinEqualsOneProcess) {
#ifndef HOPPER_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  const std::string args = " --json -q basin --plane y-ta --grid 9x7 --hops 60";
  const RunResult a = run_hopper(args + " --threads 1");
  const RunResult b =
      run_command(std::string(HOPPER_MPIEXEC) + " -np 2 --oversubscribe --allow-run-as-root " +
                  HOPPER_CLI_PATH + args);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["scheduler"], "mpi (2 ranks)");
  for (auto* j : {&ja, &jb}) {
    j->erase("scheduler");
    j->erase("threads");
    j->erase("provenance");  // names the run: its options (--threads) and time differ
  }
  EXPECT_EQ(ja.dump(), jb.dump());
#endif
}

#ifdef HOPPER_MPIEXEC
namespace {

/// `mpirun -np 2 hopper args` (or an MPMD line "args : -np 1 hopper args2" when `second` is
/// given), killed after 60 s; the wall time it took.
struct MpiRun {
  RunResult r;
  double seconds = 0;
};
MpiRun run_mpi(const std::string& args, const std::string& second = "") {
  const std::string launcher =
      "timeout -s KILL 60 " + std::string(HOPPER_MPIEXEC) + " --oversubscribe --allow-run-as-root ";
  const std::string line = second.empty() ? launcher + "-np 2 " + HOPPER_CLI_PATH + " " + args
                                          : launcher + "-np 1 " + HOPPER_CLI_PATH + " " + args +
                                                " : -np 1 " + HOPPER_CLI_PATH + " " + second;
  const auto t0 = std::chrono::steady_clock::now();
  MpiRun m;
  m.r = run_command(line);
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

/// hopper's own lines on stderr (mpirun may add its notice about a non-zero exit).
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> out;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("[error]", 0) == 0) out.push_back(line);
  return out;
}

void expect_mpi_failure(const MpiRun& m, int code, const std::string& part) {
  EXPECT_EQ(m.r.status, code) << m.r.err;
  EXPECT_LT(m.seconds, 10.0) << "every rank must learn of the failure at once";
  const auto lines = error_lines(m.r.err);
  ASSERT_EQ(lines.size(), 1u) << m.r.err;
  EXPECT_NE(lines[0].find(part), std::string::npos) << lines[0];
}

}  // namespace
#endif

// Issue 18, item 1: a failure that only rank 0 sees ends every rank at once with one line.
TEST(SweepCli, MpiRankZeroFailureEndsEveryRank) {
#ifndef HOPPER_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  const std::string plain = temp("plainfile");
  std::ofstream(plain) << "a file, not a folder\n";
  expect_mpi_failure(run_mpi("sweep --grid Fmax=2000:3000:12 --out " + plain + "/x.csv"), 2,
                     "[error] --out: cannot write '");
  expect_mpi_failure(run_mpi("basin --grid 10x10 --out " + plain + "/b.csv"), 2,
                     "[error] --out: cannot write '");
  // A journal of another sweep, seen by rank 0 only.
  const std::string other = temp("other_journal.csv");
  std::ofstream(other + ".journal") << R"({"journal":"hopper-sweep","shard":"0/1","sweep":"x"})"
                                    << "\n";
  expect_mpi_failure(run_mpi("sweep --grid Fmax=2000:3000:12 --resume --out " + other), 2,
                     "belongs to a different sweep or shard");
  std::remove((other + ".journal").c_str());
  // Without a journal, --resume starts from the beginning (also under MPI).
  const std::string fresh = temp("mpi_fresh.csv");
  std::remove((fresh + ".journal").c_str());
  const MpiRun ok = run_mpi("-q sweep --grid Fmax=2000:3000:3 --resume --out " + fresh);
  EXPECT_EQ(ok.r.status, 0) << ok.r.err;
  EXPECT_TRUE(error_lines(ok.r.err).empty()) << ok.r.err;
  EXPECT_GT(read_file(fresh).size(), 100u);
#endif
}

// Item 9: ranks started with different options (or input files) stop before any work.
TEST(SweepCli, MpiRanksAgreeOnOneConfiguration) {
#ifndef HOPPER_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  const std::string out = " --out " + temp("mixed.csv");
  expect_mpi_failure(
      run_mpi("sweep --grid Fmax=2000:3000:4" + out, "sweep --grid Fmax=2000:3100:4" + out), 2,
      "rank 1 runs another configuration than rank 0");
  expect_mpi_failure(
      run_mpi("sweep --grid Fmax=2000:3000:4" + out, "sweep --grid nope=1:2:3" + out), 2,
      "[error] rank 1: --grid: unknown parameter 'nope'");
  EXPECT_FALSE(std::ifstream(temp("mixed.csv")).good());
  EXPECT_FALSE(std::ifstream(temp("mixed.csv") + ".journal").good());
#endif
}

// Item 11: bad input is one line, not one per rank; commands that do not distribute refuse.
TEST(SweepCli, MpiPrintsOnceAndRefusesCommandsThatDoNotDistribute) {
#ifndef HOPPER_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  const std::string out = " --out " + temp("once.csv");
  expect_mpi_failure(run_mpi("sweep --grid nope=1:2:3" + out), 2,
                     "[error] --grid: unknown parameter 'nope'");
  expect_mpi_failure(run_mpi("simulate --hops 2"), 2, "[error] simulate does not run on several");
  expect_mpi_failure(run_mpi("merge a.csv --out b.csv"), 2,
                     "[error] merge does not run on several");
#endif
}

TEST(SweepCli, ShardsMergeIntoTheUnshardedRunAndMergeRefusesBadSets) {
  const std::string full = temp("full.csv"), s0 = temp("s0.csv"), s1 = temp("s1.csv"),
                    s2 = temp("s2.csv"), merged = temp("merged.csv"), other = temp("other.csv");
  ASSERT_EQ(run_hopper("-q sweep " + kGrid + " --out " + full).status, 0);
  ASSERT_EQ(run_hopper("-q sweep " + kGrid + " --shard 0/3 --out " + s0).status, 0);
  ASSERT_EQ(run_hopper("-q sweep " + kGrid + " --shard 1/3 --out " + s1).status, 0);
  ASSERT_EQ(run_hopper("-q sweep " + kGrid + " --shard 2/3 --out " + s2).status, 0);
  const auto j = run_hopper_json("merge " + s2 + " " + s0 + " " + s1 + " --out " + merged);
  EXPECT_EQ(j["points"], 6);
  EXPECT_EQ(read_file(merged), read_file(full));
  expect_input_error("merge " + s0 + " " + s1 + " --out " + temp("gap.csv"), "is missing");
  expect_input_error("merge " + s0 + " " + s1 + " " + s2 + " " + s1 + " --out " + temp("dup.csv"),
                     "is in both");
  ASSERT_EQ(
      run_hopper("-q sweep --grid Fmax=2000:3000:3 --grid m=75:85:2 --seed 7 --shard 2/3 --out " +
                 other)
          .status,
      0);
  expect_input_error("merge " + s0 + " " + s1 + " " + other + " --out " + temp("mix.csv"),
                     "different sweep");
}

TEST(SweepCli, AKilledSweepResumedEqualsAnUninterruptedOne) {
  // LIM1 makes each point take long enough (~0.1 s) to kill the run half-way.
  const std::string args =
      "-q sweep --grid Fmax=2200:2800:10 --lim-dim 1 --lim-iterations 60 --threads 1 --out ";
  const std::string whole = temp("whole.csv"), killed = temp("killed.csv");
  ASSERT_EQ(run_hopper(args + whole).status, 0);
  std::remove((killed + ".journal").c_str());
  const pid_t child = fork();
  if (child == 0) {
    execl(HOPPER_CLI_PATH, HOPPER_CLI_PATH, "-q", "sweep", "--grid", "Fmax=2200:2800:10",
          "--lim-dim", "1", "--lim-iterations", "60", "--threads", "1", "--out", killed.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int lines = 0;
  for (int i = 0; i < 2000 && lines < 6; ++i) {  // header + 5 of 10 points
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const std::string j = read_file(killed + ".journal");
    lines = static_cast<int>(std::count(j.begin(), j.end(), '\n'));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it was killed";
  EXPECT_FALSE(std::ifstream(killed).good()) << "no CSV from a killed run";
  const RunResult r = run_hopper(args.substr(3) + killed + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("resumed"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(killed), read_file(whole));
  EXPECT_FALSE(std::ifstream(killed + ".journal").good()) << "journal removed when done";
}

namespace {

/// The a_S of the base parameters, frozen, and the fold of its orbits in `parameter`.
struct FoldCase {
  SystemSpec base;
  Controller controller;
  ContinuationResult result;
};

FoldCase fold_case(ForceLength fl, ForceVelocity fv, const std::string& parameter) {
  FoldCase f;
  f.base.fl = fl;
  f.base.fv = fv;
  f.controller = symmetric_controller(f.base);
  ContinuationOptions o;
  o.parameter = parameter;
  const double b = f.base.parameters.get(parameter);
  o.from = 0.5 * b;
  o.to = 1.5 * b;
  f.result = continue_fixed_points(f.base, *f.controller.activation, f.controller.start_height, o);
  return f;
}

/// Fixed points of the frozen signal at parameter value p within +-window of y.
std::vector<double> fixed_points_near(const FoldCase& f, const std::string& parameter, double p,
                                      double y, double window) {
  SystemSpec s = f.base;
  s.parameters.set(parameter, p);
  std::vector<double> out;
  for (const auto& fp :
       find_fixed_points(s.model(), *f.controller.activation, y - window, y + window, 400))
    if (fp.ok()) out.push_back(fp.y);
  return out;
}

}  // namespace

TEST(Continuation, ConstantLinearFoldInFmaxMatchesABruteForceScanAndTheMassScaling) {
  const FoldCase f = fold_case(ForceLength::constant, ForceVelocity::linear, "Fmax");
  ASSERT_TRUE(f.result.ok()) << f.result.message;
  ASSERT_EQ(f.result.branches.size(), 1u);  // the stable and unstable orbits are one branch
  ASSERT_EQ(f.result.bifurcations.size(), 1u);
  const Bifurcation& fold = f.result.bifurcations[0];
  EXPECT_EQ(fold.type, "fold");
  EXPECT_LE(std::abs(fold.floquet - 1.0), 1e-6);
  EXPECT_LE(fold.bracket, 1e-6);
  // Between the base orbits (1.0279 unstable, 1.0858 stable at Fmax = 2500).
  EXPECT_GT(fold.y, 1.03);
  EXPECT_LT(fold.y, 1.08);
  // Brute force: at 1 % of the parameter distance two orbits on the base side, none beyond.
  const double d = 0.01 * std::abs(fold.parameter - 2500.0);
  const double towards_base = fold.parameter + (fold.parameter > 2500 ? -d : d);
  const double beyond = fold.parameter + (fold.parameter > 2500 ? d : -d);
  EXPECT_EQ(fixed_points_near(f, "Fmax", towards_base, fold.y, 0.02).size(), 2u);
  EXPECT_EQ(fixed_points_near(f, "Fmax", beyond, fold.y, 0.02).size(), 0u);
  // The dynamics depend on Fmax / m only (eq. 8): the fold in m sits at m = 80 * 2500 / Fmax*.
  const FoldCase fm = fold_case(ForceLength::constant, ForceVelocity::linear, "m");
  ASSERT_EQ(fm.result.bifurcations.size(), 1u);
  EXPECT_NEAR(fm.result.bifurcations[0].parameter, 80.0 * 2500.0 / fold.parameter, 1e-6);
  EXPECT_NEAR(fm.result.bifurcations[0].y, fold.y, 1e-6);
}

TEST(Continuation, FloquetMultiplierAlongTheBranchEqualsFiniteDifferencesOfP) {
  const FoldCase f = fold_case(ForceLength::constant, ForceVelocity::linear, "Fmax");
  ASSERT_TRUE(f.result.ok());
  const auto& pts = f.result.branches.at(0).points;
  int checked_stable = 0, checked_unstable = 0;
  for (std::size_t i = 5; i < pts.size(); i += pts.size() / 7) {
    SystemSpec s = f.base;
    s.parameters.Fmax = pts[i].parameter;
    const HopperModel model = s.model();
    SimulationOptions tight;
    tight.tolerances.abs_tol = 1e-14;
    tight.tolerances.rel_tol = 1e-13;
    auto P = [&](double y) {
      return apex_return(model, *f.controller.activation, y, tight).next_apex;
    };
    // Mean of the one-sided slopes, Richardson-extrapolated in h (P is only C1 at y*: the stance's
    // kinks).
    auto slope = [&](double h) {
      return 0.5 * ((P(pts[i].y + h) - P(pts[i].y)) / h + (P(pts[i].y) - P(pts[i].y - h)) / h);
    };
    const double fd = 2 * slope(1e-6) - slope(2e-6);
    EXPECT_NEAR(pts[i].floquet, fd, 2e-4) << "Fmax = " << pts[i].parameter;
    (pts[i].stable ? checked_stable : checked_unstable)++;
  }
  EXPECT_GT(checked_stable, 1);
  EXPECT_GT(checked_unstable, 1);
}

TEST(ContinueCli, FoldsOfTwoSystemsAndTwoParametersShowInTheReturnMap) {
  struct Case {
    std::string system, parameter;
    double base;
  };
  for (const Case& c : {Case{"--fl constant --fv linear", "Fmax", 2500.0},
                        Case{"--fl hill --fv linear", "m", 80.0}}) {
    const auto j = run_hopper_json("continue " + c.system + " --vary " + c.parameter);
    ASSERT_GE(j["bifurcations"].size(), 1u) << c.system;
    const auto& fold = j["bifurcations"][0];
    ASSERT_EQ(fold["type"], "fold");
    const double p = fold["value"].get<double>(), y = fold["y_star"].get<double>();
    EXPECT_LE(std::abs(fold["floquet"].get<double>() - 1.0), 0.01);
    const std::string profile = temp("frozen.json");
    ASSERT_EQ(run_hopper("-q symmetric " + c.system + " --out " + profile).status, 0);
    const double d = 0.01 * std::abs(p - c.base);
    auto count = [&](double value) {
      char range[64];
      std::snprintf(range, sizeof range, " --range %.6f %.6f --points 400", y - 0.02, y + 0.02);
      const auto r = run_hopper_json("returnmap --activation " + profile + " --param " +
                                     c.parameter + "=" + std::to_string(value) + range);
      return r["fixed_points"].size();
    };
    const double towards_base = p > c.base ? p - d : p + d, beyond = p > c.base ? p + d : p - d;
    EXPECT_EQ(count(towards_base), 2u) << c.system << " " << c.parameter << " = " << towards_base;
    EXPECT_EQ(count(beyond), 0u) << c.system << " " << c.parameter << " = " << beyond;
  }
}

TEST(ContinueCli, ProfilesAreFrozenUnlessRedesigned) {
  const std::string profile = temp("aS_base.json");
  ASSERT_EQ(run_hopper("-q symmetric --out " + profile).status, 0);
  const auto frozen = run_hopper_json("analyze --activation " + profile + " --param Fmax=2300");
  const auto redesigned =
      run_hopper_json("analyze --activation " + profile + " --param Fmax=2300 --redesign");
  const auto base = run_hopper_json("analyze --activation " + profile);
  // Redesign rebuilds a_S on the new system: y* stays at the stored y0.
  EXPECT_NEAR(redesigned["y_max"].get<double>(), base["y_max"].get<double>(), 1e-8);
  EXPECT_GT(std::abs(frozen["y_max"].get<double>() - base["y_max"].get<double>()), 1e-3);
}

namespace {

/// Roots of P(P(y)) - y in [lo, hi] by sign changes on a grid: the fixed points of P and
/// the points of its 2-cycles.
int two_cycle_roots(const HopperModel& model, const Activation& a, double lo, double hi) {
  SimulationOptions tight;
  tight.tolerances.abs_tol = 1e-13;
  tight.tolerances.rel_tol = 1e-12;
  auto g = [&](double y) {
    const ApexReturn r1 = apex_return(model, a, y, tight);
    if (!r1.ok) return std::nan("");
    const ApexReturn r2 = apex_return(model, a, r1.next_apex, tight);
    return r2.ok ? r2.next_apex - y : std::nan("");
  };
  int roots = 0;
  const int n = 800;
  double prev = g(lo);
  for (int i = 1; i <= n; ++i) {
    const double cur = g(lo + (hi - lo) * i / n);
    if (std::isfinite(prev) && std::isfinite(cur) && prev * cur < 0) ++roots;
    prev = cur;
  }
  return roots;
}

}  // namespace

TEST(Continuation, PeriodDoublingOfAnAsymmetricBaselineShowsATwoCycleOnOneSide) {
  // The GA baseline of hill-linear (floquet -0.53 at Fmax = 2500), frozen, loses stability
  // through mu = -1 as the muscle weakens.
  const std::string path =
      std::string(HOPPER_SOURCE_DIR) + "/results/activations/asym_hill-linear.json";
  const Controller c = controller_from_file(path, {}, SystemSpec{});
  ContinuationOptions o;
  o.from = 1250;
  o.to = 3750;
  const ContinuationResult r = continue_fixed_points(c.system, *c.activation, c.start_height, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const Bifurcation* pd = nullptr;
  for (const auto& b : r.bifurcations)
    if (b.type == "period_doubling") pd = &b;
  ASSERT_NE(pd, nullptr) << r.brief();
  EXPECT_LE(std::abs(pd->floquet + 1.0), 1e-6);
  EXPECT_LE(pd->bracket, 1e-6);
  // Brute force at 0.1 % of the distance to the base value on either side (at 1 % the
  // 2-cycle is already ~5 mm wide and meets other roots of P o P): within 2 mm of y*, P o P
  // has the fixed point alone on the base side and the fixed point plus a 2-cycle (3 roots)
  // beyond, where mu < -1 (a supercritical flip).
  const double d = 0.001 * std::abs(2500.0 - pd->parameter);
  auto roots_at = [&](double p) {
    SystemSpec s = c.system;
    s.parameters.Fmax = p;
    return two_cycle_roots(s.model(), *c.activation, pd->y - 0.002, pd->y + 0.002);
  };
  const double towards_base = pd->parameter + (pd->parameter < 2500 ? d : -d);
  const double beyond = pd->parameter + (pd->parameter < 2500 ? -d : d);
  EXPECT_EQ(roots_at(towards_base), 1) << "PD at Fmax = " << pd->parameter;
  EXPECT_EQ(roots_at(beyond), 3) << "PD at Fmax = " << pd->parameter;
}

TEST(ContinueCli, LimAlongTheBranchAndTheFigureFiles) {
  const std::string dir = temp("fig"), csv = temp("branch.csv");
  const auto j = run_hopper_json(
      "continue --vary Fmax --from 2300 --to 2600 --lim-dim 1 "
      "--lim-iterations 40 --max-step 0.1 --no-render --figures " +
      dir + " --out " + csv);
  int with_lim = 0, stable = 0;
  for (const auto& b : j["branches"])
    for (const auto& p : b["points"]) {
      stable += p["stable"].get<bool>();
      with_lim += p.contains("LIM1") && p["LIM1"].get<double>() > 0;
      EXPECT_EQ(p.contains("LIM1"), p["stable"].get<bool>());
    }
  EXPECT_GT(stable, 3);
  EXPECT_EQ(with_lim, stable);
  EXPECT_TRUE(std::ifstream(dir + "/bifurcation_constant-linear_Fmax.gp").good());
  EXPECT_NE(read_file(csv).find("\nbranch,point,Fmax,y_star,floquet,period,stable,LIM1"),
            std::string::npos);
}
