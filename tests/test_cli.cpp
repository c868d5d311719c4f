// The command line as a user meets it: bad input gives one clear line and exit 2, a
// computation that cannot deliver exits 1, --json prints exactly one JSON object.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct RunResult {
  int status;
  std::string out;
  std::string err;
};

/// `prefix` (e.g. "cd DIR &&" or "VAR=x"; may be empty) before the CLI, for runs from
/// another folder or with another environment.
RunResult run_with(const std::string& prefix, const std::string& args) {
  static int calls = 0;  // ctest runs tests in parallel processes: one file per call
  const std::string err_file = ::testing::TempDir() + "stderr_" + std::to_string(getpid()) + "_" +
                               std::to_string(++calls) + ".txt";
  const std::string cmd = prefix + " " + HOPPER_CLI_PATH + " " + args + " 2>" + err_file;
  RunResult r{-1, "", ""};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  return r;
}

RunResult run(const std::string& args) { return run_with("", args); }

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

void expect_input_error(const std::string& args, const std::string& message_part) {
  const RunResult r = run(args);
  EXPECT_EQ(r.status, 2) << args << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(message_part), std::string::npos) << args << "\nstderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << args;
}

}  // namespace

TEST(CliBadInput, EachValidatedInputExitsTwoWithAMessage) {
  expect_input_error("symmetric --fl foo --fv linear", "unknown force-length relation 'foo'");
  expect_input_error("symmetric --fv bar", "unknown force-velocity relation 'bar'");
  expect_input_error("symmetric --param nope=1", "unknown parameter 'nope'");
  expect_input_error("symmetric --param m=abc", "not a finite number");
  expect_input_error("symmetric --param Fmax", "expects name=value");
  for (const char* p : {"m", "g", "l0", "Fmax", "w", "K", "N", "k"}) {
    expect_input_error(std::string("symmetric --param ") + p + "=0", "must be positive");
    expect_input_error(std::string("symmetric --param ") + p + "=-1", "must be positive");
  }
  expect_input_error("symmetric --param vmax=0", "vmax must be negative");
  expect_input_error("symmetric --param vmax=2", "vmax must be negative");
  expect_input_error("symmetric --y0 0.9", "must exceed l0");
  expect_input_error("no-such-command", "unknown command 'no-such-command'");
  expect_input_error("simulate --hops 0", "--hops");
  expect_input_error("returnmap --range 1.1 1.0", "--range");
  expect_input_error("symmetric --params /nonexistent/config.json", "cannot open config file");
  expect_input_error("symmetric --params " + write_temp("bad_config.json", "{\"m\": \"x\"}"),
                     "not a number");
}

TEST(CliBadInput, MalformedProfileFilesAreRejected) {
  expect_input_error("analyze --activation /nonexistent.json", "cannot open profile file");
  expect_input_error("analyze --activation " + ::testing::TempDir(), "is not a regular file");
  expect_input_error("analyze --activation /tmp/", "is not a regular file");
  expect_input_error("analyze --activation " + write_temp("p1.json", "{ not json"),
                     "not valid JSON");
  expect_input_error("analyze --activation " + write_temp("p2.json", "{\"format\": \"other\"}"),
                     "not a hopper profile");
  expect_input_error(
      "analyze --activation " +
          write_temp("p3.json",
                     R"({"format":"hopper-profile","system":{"fl":"constant","fv":"linear"}})"),
      "\"activation\" missing");
  expect_input_error(
      "analyze --activation " +
          write_temp("p4.json",
                     R"({"format":"hopper-profile","system":{"fl":"constant","fv":"linear"},
                      "activation":{"kind":"warp"}})"),
      "unknown activation kind 'warp'");
  expect_input_error(
      "analyze --activation " +
          write_temp("p5.json",
                     R"({"format":"hopper-profile","system":{"fl":"constant","fv":"linear"},
                      "activation":{"kind":"symmetric","kappa":"big","y0_m":1.08}})"),
      "activation.kappa must be a number");
  expect_input_error(
      "analyze --activation " +
          write_temp("p6.json", R"({"format":"hopper-profile","system":{"fl":"cubic","fv":"linear"},
                      "activation":{"kind":"symmetric","kappa":1.5,"y0_m":1.08}})"),
      "unknown force-length relation");
}

TEST(CliComputation, ImpossibleDesignExitsOne) {
  const RunResult r = run("symmetric --param Fmax=500");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot stop the fall"), std::string::npos) << r.err;
  // Constant f_v is only marginally stable (mu = 1): no LIM for it.
  const RunResult m = run("symmetric --fl hill --fv constant --lim");
  EXPECT_EQ(m.status, 1);
  EXPECT_NE(m.err.find("needs an asymptotically stable orbit"), std::string::npos) << m.err;
}

TEST(CliJson, SymmetricRoundTripsThroughAProfileFile) {
  const std::string profile = ::testing::TempDir() + "cl_profile.json";
  const RunResult r = run("symmetric --fl constant --fv linear --json --out " + profile);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object on stdout
  for (const char* key :
       {"y_max", "frequency", "period", "floquet", "C_EL", "W_CE", "P_H", "P_W", "kappa", "y0"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_NEAR(j["y_max"].get<double>(), 1.086, 0.002);
  const RunResult a = run("analyze --json --activation " + profile);
  ASSERT_EQ(a.status, 0) << a.err;
  const auto k = nlohmann::json::parse(a.out);
  EXPECT_NEAR(k["floquet"].get<double>(), j["floquet"].get<double>(), 1e-9);
  EXPECT_NEAR(k["P_W"].get<double>(), j["P_W"].get<double>(), 1e-9);
}

TEST(CliJson, LimSaysWhenItIsTheBoxsEdge) {
  // A profile where DynIn finds no diverging start in the Table 3 box (its thin failing set is
  // DynIn's blind spot, docs/lim.md): LIM2 = y* = R_initial, flagged; Hill-Hill a_S: LIM2
  // 0.1616 < R_initial.
  const std::string robust =
      std::string(HOPPER_SOURCE_DIR) + "/tests/data/thin_failing_set_constant-hill.json";
  const RunResult a = run("lim --dim 2 --json --activation " + robust);
  ASSERT_EQ(a.status, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_TRUE(j["limited_by_box"].get<bool>());
  EXPECT_NEAR(j["LIM2"].get<double>(), j["y_star"].get<double>(), 1e-9);
  const RunResult b = run("lim --dim 2 --json --fl hill --fv hill");
  ASSERT_EQ(b.status, 0) << b.err;
  const auto k = nlohmann::json::parse(b.out);
  EXPECT_FALSE(k["limited_by_box"].get<bool>());
  EXPECT_NEAR(k["LIM2"].get<double>(), 0.1616, 5e-4);
  EXPECT_LT(k["LIM2"].get<double>(), k["R_initial"].get<double>());
}

TEST(CliProgress, AShortRunWithoutATerminalPrintsNoProgress) {
  // stderr is a file here, not a terminal; LIM1 of a_S with 100 trajectories takes
  // milliseconds (0.4 s in the sanitizer build, whose 500-trajectory run is 0.9 s and crossed
  // the second on a loaded machine), far under the second before which the progress display
  // stays silent (it used to print 11 lines).
  const RunResult r = run("lim --dim 1 --fl hill --fv hill --iterations 100");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("LIM1"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("trajectories"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('%'), std::string::npos) << r.err;
}

TEST(CliSimulate, WritesTidyCsv) {
  const std::string csv = ::testing::TempDir() + "traj.csv";
  const RunResult r = run("simulate --fl hill --fv hill --hops 3 --dt 0.01 --json --out " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["hops"].get<int>(), 3);
  EXPECT_EQ(j["status"].get<std::string>(), "apex");
  std::ifstream in(csv);
  std::string units, header;
  std::getline(in, units);
  std::getline(in, header);
  EXPECT_EQ(units, "# units: t=s, y=m, ydot=m/s, ta=s, a=1, force=N, phase=-");
  EXPECT_EQ(header, "t,y,ydot,ta,a,force,phase");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, j["rows"].get<int>());
  EXPECT_GT(rows, 140);  // 1.5 s at 0.01 s
}

// A character device is written directly (no temporary beside it): /dev/null takes the rows,
// and /dev/stdout shows they are the same one-row-per-apex CSV a file would get.
TEST(CliSimulate, WritesToDevicesDirectly) {
  const RunResult null_run = run("simulate --hops 5 --apex-only --json --out /dev/null");
  ASSERT_EQ(null_run.status, 0) << null_run.err;
  EXPECT_EQ(nlohmann::json::parse(null_run.out)["rows"].get<int>(), 5);
  const RunResult stdout_run = run("-q simulate --hops 2 --apex-only --out /dev/stdout");
  ASSERT_EQ(stdout_run.status, 0) << stdout_run.err;
  EXPECT_EQ(stdout_run.out.substr(0, stdout_run.out.find('\n')),
            "# units: hop=-, t=s, y=m, period=s, hop_status=-");
  EXPECT_NE(stdout_run.out.find("\nhop,t,y,period,hop_status\n"), std::string::npos);
  EXPECT_EQ(std::count(stdout_run.out.begin(), stdout_run.out.end(), '\n'), 4);
}

// `hopper` delegates the GA-backed commands to `hopper-search` beside it (apps/main.cpp):
// both list the same commands with the same descriptions, and a delegated command keeps the
// name `hopper` in its messages.
TEST(CliSplit, HopperListsEveryCommandOfHopperSearch) {
  auto commands = [](const std::string& help) {
    std::vector<std::string> lines;
    const auto start = help.find("Subcommands:");
    std::istringstream in(help.substr(start == std::string::npos ? help.size() : start));
    for (std::string line; std::getline(in, line);)
      if (line.rfind("  ", 0) == 0) lines.push_back(line);
    std::sort(lines.begin(), lines.end());
    return lines;
  };
  const std::string path(HOPPER_CLI_PATH);
  const std::string search = path.substr(0, path.rfind('/') + 1) + "hopper-search";
  FILE* pipe = popen((search + " --help").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string search_help;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) search_help += buf.data();
  ASSERT_EQ(pclose(pipe), 0);
  const RunResult r = run("--help");
  ASSERT_EQ(r.status, 0);
  const auto listed = commands(r.out);
  EXPECT_GE(listed.size(), 13u);
  EXPECT_EQ(listed, commands(search_help));
  expect_input_error("ga --no-such-option", "(see hopper ga --help)");
  expect_input_error("-q merge --no-such-option", "(see hopper merge --help)");
}

// The point of the split (docs/performance.md "Start-up"): `hopper` itself loads neither
// pagmo nor MPI, whose shared libraries cost ~35 MB and ~2.5 ms per start before main.
TEST(CliSplit, HopperLinksNeitherPagmoNorMpi) {
#ifndef HOPPER_CLI_LEAN
  GTEST_SKIP() << "unity build: the layers' unity objects bring genetic_search.o along";
#endif
  if (std::system("command -v readelf >/dev/null 2>&1") != 0) GTEST_SKIP() << "no readelf";
  FILE* pipe = popen(("readelf -d " + std::string(HOPPER_CLI_PATH)).c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string dynamic;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) dynamic += buf.data();
  ASSERT_EQ(pclose(pipe), 0);
  EXPECT_NE(dynamic.find("(NEEDED)"), std::string::npos) << dynamic;
  EXPECT_EQ(dynamic.find("libpagmo"), std::string::npos) << dynamic;
  EXPECT_EQ(dynamic.find("libmpi"), std::string::npos) << dynamic;
  EXPECT_EQ(dynamic.find("libboost_serialization"), std::string::npos) << dynamic;
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A fresh empty folder under the test's temporary folder.
std::string fresh_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + name + "_" + std::to_string(getpid());
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

}  // namespace

TEST(CliReplay, ARecordedRunRepeatsFromItsConfigWithTheSameJson) {
  const std::string dir = fresh_dir("run_record") + "/r1";
  const RunResult first = run("analyze --fl hill --fv hill --param m=82 --json --run-dir " + dir);
  ASSERT_EQ(first.status, 0) << first.err;
  // The record: the options, argv and exit status, and the very stdout the user saw.
  const std::string config = read_text(dir + "/config.toml");
  EXPECT_NE(config.find("[analyze]"), std::string::npos) << config;
  EXPECT_NE(config.find("fl=\"hill\""), std::string::npos) << config;
  EXPECT_NE(config.find("param=\"m=82\""), std::string::npos) << config;
  const auto command = nlohmann::json::parse(read_text(dir + "/command.json"));
  EXPECT_EQ(command["exit_status"], 0);
  EXPECT_EQ(command["argv"][1], "analyze");
  EXPECT_EQ(read_text(dir + "/stdout.txt"), first.out);

  const RunResult replay = run("--config " + dir + "/config.toml analyze");
  ASSERT_EQ(replay.status, 0) << replay.err;
  auto a = nlohmann::json::parse(first.out);
  auto b = nlohmann::json::parse(replay.out);
  EXPECT_EQ(a["provenance"]["command"], "hopper --json analyze --fl hill --fv hill --param m=82");
  EXPECT_EQ(a["provenance"]["options"]["analyze"]["param"], "\"m=82\"");
  a["provenance"].erase("written_utc");
  b["provenance"].erase("written_utc");
  EXPECT_EQ(a.dump(2), b.dump(2));
  // The command line wins over the file; a second record into the same folder is refused.
  const RunResult heavier = run("--config " + dir + "/config.toml analyze --param m=90");
  ASSERT_EQ(heavier.status, 0) << heavier.err;
  EXPECT_NE(nlohmann::json::parse(heavier.out)["y_max"], a["y_max"]);
  expect_input_error("analyze --run-dir " + dir, "already holds a recorded run");
}

TEST(CliReplay, WriteConfigPrintsTheEffectiveOptionsAndRunsNothing) {
  const RunResult r = run("lim --fl linear --dim 2 --write-config");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("[lim]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fl=\"linear\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dim=2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fv=\"linear\""), std::string::npos) << "defaults are written too";
  expect_input_error("--config " + write_temp("params.json", "{\"Fmax\": 2000}") + " analyze",
                     "--params");
  expect_input_error(
      "--config " + write_temp("bad.toml", "[analyze]\nno-such-option=1\n") + " analyze",
      "no-such-option");
}

TEST(CliData, BaselinesAreFoundFromAnyFolderAndAMissingOneSaysHowToMakeIt) {
  const std::string args =
      "compare --systems hill-hill --controllers asym --no-lim --no-files --json";
  const RunResult here = run_with("cd " HOPPER_SOURCE_DIR " &&", args);
  ASSERT_EQ(here.status, 0) << here.err;
  const std::string elsewhere_dir = fresh_dir("elsewhere");
  const RunResult elsewhere = run_with("cd '" + elsewhere_dir + "' &&", args);
  ASSERT_EQ(elsewhere.status, 0) << elsewhere.err;
  const auto a = nlohmann::json::parse(here.out), b = nlohmann::json::parse(elsewhere.out);
  // The same file, wherever the command runs (named relative to the folder it ran in).
  ASSERT_EQ(a["controllers"].size(), 1u);
  EXPECT_EQ(a["controllers"][0]["measures"], b["controllers"][0]["measures"]);
  EXPECT_EQ(a["controllers"][0]["source"], "results/activations/asym_hill-hill.json");
  EXPECT_EQ(b["controllers"][0]["source"],
            HOPPER_SOURCE_DIR "/results/activations/asym_hill-hill.json");
  EXPECT_FALSE(std::ifstream(elsewhere_dir + "/results").good()) << "nothing written there";
  const std::string empty = fresh_dir("no_baselines");
  const RunResult missing =
      run("compare --systems hill-hill --no-lim --no-files --activations-dir " + empty);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("hopper baselines --systems hill-hill"), std::string::npos)
      << missing.err;
  const RunResult bad_env = run_with("HOPPER_DATA=" + empty, args);
  EXPECT_EQ(bad_env.status, 2);
  EXPECT_NE(bad_env.err.find("HOPPER_DATA"), std::string::npos) << bad_env.err;
}

TEST(CliBadInput, AMistypedFlagGetsTheClosestOne) {
  expect_input_error("analyze --fll hill", "(did you mean --fl?)");
  expect_input_error("lim --iteratons 5", "(did you mean --iterations?)");
  expect_input_error("sweep --grid Fmax=1500:3000:3 --thread 1", "(did you mean --threads?)");
  const RunResult far = run("analyze --zzzzzzzz");
  EXPECT_EQ(far.status, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}
