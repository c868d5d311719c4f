// Hostile input and interrupted runs (issue 8): one case per row of the issue's table. Each
// asserts the exit code, the single line on stderr and that the working folder holds no
// torn, empty or stale file afterwards; the kill cases stop a child mid-run or mid-write.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli_child.hpp"

namespace {

namespace fs = std::filesystem;
using hopper::test::CliChild;
using hopper::test::Finished;
using hopper::test::lines_of;
using hopper::test::read_file;
using hopper::test::run_cli;

const std::string kProfileHead =
    R"({"format":"hopper-profile","system":{"fl":"constant","fv":"linear"},"activation":)";

std::string symmetric_profile(const std::string& fields) {
  return kProfileHead + R"({"kind":"symmetric","kappa":1.5,"y0_m":1.08)" + fields + "}}";
}

/// Input files every case may use, written into a fresh folder per test.
void write_inputs(const std::string& dir) {
  auto put = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name, std::ios::binary) << text;
  };
  const std::string nest(200000, '[');
  put("deep_profile.json", kProfileHead.substr(0, kProfileHead.find("\"system\"")) +
                               R"("system":{"fl":"constant","fv":"linear","parameters":)" + nest +
                               std::string(200000, ']') +
                               R"(},"activation":{"kind":"constant","a":0.5}})");
  put("deep_config.json", R"({"parameters":)" + nest + std::string(200000, ']') + "}");
  // A baseline folder whose constant-linear a_H records a non-number orbit height.
  fs::create_directories(dir + "/bad_baselines");
  {
    std::string baseline = read_file(std::string(HOPPER_SOURCE_DIR) +
                                     "/results/activations/asym_constant-linear.json");
    const auto at = baseline.find("\"y_max\"", baseline.find("\"orbit\""));
    const auto end = baseline.find_first_of(",}", at);
    baseline.replace(at, end - at, "\"y_max\": \"high\"");
    put("bad_baselines/asym_constant-linear.json", baseline);
  }
  put("half_2e7.json", symmetric_profile(R"(,"half_intervals":20000000)"));
  put("half_1e8.json", symmetric_profile(R"(,"half_intervals":1e8)"));
  put("half_1.5e9.json", symmetric_profile(R"(,"half_intervals":1.5e9)"));
  put("kappa_big.json", kProfileHead + R"({"kind":"symmetric","kappa":1e308,"y0_m":1.08}})");
  put("zero.json", kProfileHead + R"({"kind":"constant","a":0}})");
  const std::string table = "t_s,a\n0,0.2\n0.1,0.9\n0.25,1\n0.4,0.3\n0.5,0.2\n";
  put("plain.csv", table);
  put("bom.csv", "\xEF\xBB\xBF" + table);
  std::string garbage;
  for (int i = 0; i < 20000; ++i) garbage += static_cast<char>(0x80 + (i * 37) % 127);
  put("garbage.csv", garbage);
  put("old.csv", "old\n");
  put("nan.csv", "t_s,a\n0,0.2\n0.1,nan\n0.25,0.3\n");
  // Sweep manifests with fields of the wrong JSON type, beside a CSV.
  put("type_sweep.csv", "point,Fmax,status\n0,1,ok\n");
  put("type_sweep.json",
      R"({"format":"hopper-sweep-manifest","sweep":5,"points":[0],"points_total":1,"rows":1})");
  put("type_points.csv", "point,Fmax,status\n0,1,ok\n");
  put("type_points.json",
      R"({"format":"hopper-sweep-manifest","sweep":"x","points":["a"],"points_total":1,"rows":1})");
  // Configurations: a table nested 10,000 deep (20 KB), another command's section, a key
  // that is no option.
  std::string deep = "[a";
  for (int i = 1; i < 10000; ++i) deep += ".a";
  put("nested.toml", deep + "]\nx=1\n");
  put("other_section.toml", "[simulate]\nhops=3\n");
  put("unknown_key.toml", "# a comment\n[analyze]\nfl=\"hill\"\nno-such-option=1\n");
}

std::set<std::string> listing(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

class Scratch : public ::testing::Test {
 protected:
  void SetUp() override {
    // Short names: messages quote paths clipped to 80 characters.
    static int serial = 0;
    dir_ = (fs::path(::testing::TempDir()) /
            ("h8_" + std::to_string(getpid()) + "_" + std::to_string(++serial)))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_inputs(dir_);
    inputs_ = listing(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string dir_;
  std::set<std::string> inputs_;
};

// ---------------------------------------------------------------------------------------
// Bad input: exit code and exactly one stderr line, no file left behind.

struct BadInput {
  const char* name;               ///< test name (row of the issue's table first)
  std::vector<std::string> args;  ///< "{dir}" is the test's folder (also the working folder)
  int exit_code;
  std::string line;                       ///< the stderr line; a trailing '*' matches a prefix
  std::vector<std::string> outputs = {};  ///< files the run may create (complete ones)
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class HostileInput : public Scratch, public ::testing::WithParamInterface<BadInput> {};

TEST_P(HostileInput, ExitsWithOneLineAndLeavesNoFile) {
  const BadInput& c = GetParam();
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(replace_all(a, "{dir}", dir_));
  const Finished r = run_cli(args, dir_);
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << "stderr:\n" << r.err;
  std::string expected = replace_all(c.line, "{dir}", dir_);
  if (!expected.empty() && expected.back() == '*') {
    expected.pop_back();
    EXPECT_EQ(lines[0].substr(0, expected.size()), expected);
  } else {
    EXPECT_EQ(lines[0], expected);
  }
  EXPECT_LE(lines[0].size(), 400u);
  std::set<std::string> allowed = inputs_;
  for (const auto& o : c.outputs) allowed.insert(o);
  for (const auto& f : listing(dir_)) EXPECT_TRUE(allowed.count(f)) << "left behind: " << f;
  for (const auto& o : c.outputs) {
    const std::string path = dir_ + "/" + o;
    if (fs::is_directory(path)) {
      EXPECT_TRUE(fs::is_empty(path)) << o;  // an output folder made ready, nothing in it
    } else if (fs::exists(path)) {
      EXPECT_GT(fs::file_size(path), 0u) << o;
    }
  }
  EXPECT_EQ(read_file(dir_ + "/old.csv"), "old\n");
}

const std::string kGaHelp = " (see hopper ga --help)";

INSTANTIATE_TEST_SUITE_P(
    CommandLine, HostileInput,
    ::testing::Values(
        // 1: deeply nested JSON is refused by the reader, without recursion.
        BadInput{"deep_profile",
                 {"analyze", "--activation", "{dir}/deep_profile.json"},
                 2,
                 "[error] profile file '{dir}/deep_profile.json' is not valid JSON here: nested "
                 "deeper than 64 levels"},
        BadInput{"deep_config_symmetric",
                 {"symmetric", "--params", "{dir}/deep_config.json"},
                 2,
                 "[error] config file '{dir}/deep_config.json' is not valid JSON here: nested "
                 "deeper than 64 levels"},
        BadInput{"deep_config_analyze",
                 {"analyze", "--params", "{dir}/deep_config.json"},
                 2,
                 "[error] config file '{dir}/deep_config.json' is not valid JSON here: nested "
                 "deeper than 64 levels"},
        BadInput{"deep_config_compare",
                 {"compare", "--params", "{dir}/deep_config.json", "--out-dir", "{dir}/out"},
                 2,
                 "[error] config file '{dir}/deep_config.json' is not valid JSON here: nested "
                 "deeper than 64 levels",
                 {"out"}},
        // 2: the start state is finite and bounded.
        BadInput{"start_nan_ydot",
                 {"simulate", "--start", "1.1", "nan", "0"},
                 2,
                 "[error] --start: must be a finite number in [-1000, 1000] (got 'nan') (see "
                 "hopper simulate --help)"},
        BadInput{"start_nan_ta",
                 {"simulate", "--start", "1.1", "0", "nan"},
                 2,
                 "[error] --start: must be a finite number in [-1000, 1000] (got 'nan') (see "
                 "hopper simulate --help)"},
        BadInput{"start_huge_ydot",
                 {"simulate", "--start", "1.1", "1e200", "0"},
                 2,
                 "[error] --start: must be a finite number in [-1000, 1000] (got '1e200') (see "
                 "hopper simulate --help)"},
        BadInput{"start_inf_ydot",
                 {"simulate", "--start", "1.1", "inf", "0"},
                 2,
                 "[error] --start: must be a finite number in [-1000, 1000] (got 'inf') (see "
                 "hopper simulate --help)"},
        BadInput{"start_fast_ydot",
                 {"simulate", "--start", "1.1", "500", "0"},
                 2,
                 "[error] --start: ydot must lie in [-100, 100] m/s (got 500)"},
        // 3: a profile cannot ask for unbounded work.
        BadInput{"half_intervals_2e7",
                 {"analyze", "--activation", "{dir}/half_2e7.json"},
                 2,
                 "[error] profile file '{dir}/half_2e7.json': activation.half_intervals must be an "
                 "integer in [4, 65536] (got 2e+07)"},
        BadInput{"half_intervals_1e8_simulate",
                 {"simulate", "--activation", "{dir}/half_1e8.json"},
                 2,
                 "[error] profile file '{dir}/half_1e8.json': activation.half_intervals must be an "
                 "integer in [4, 65536] (got 1e+08)"},
        BadInput{"half_intervals_1_5e9",
                 {"lim", "--activation", "{dir}/half_1.5e9.json"},
                 2,
                 "[error] profile file '{dir}/half_1.5e9.json': activation.half_intervals must be "
                 "an integer in [4, 65536] (got 1.5e+09)"},
        // 4: GA budgets are bounded, also in combination (memory estimate).
        BadInput{"ga_generations",
                 {"ga", "--generations", "100000000"},
                 2,
                 "[error] --generations: must be an integer in [1, 1000000] (got '100000000')" +
                     kGaHelp},
        BadInput{
            "ga_population",
            {"ga", "--population", "100000000"},
            2,
            "[error] --population: must be an integer in [4, 100000] (got '100000000')" + kGaHelp},
        BadInput{"ga_nodes",
                 {"ga", "--nodes", "100000000"},
                 2,
                 "[error] --nodes: must be an integer in [2, 1000] (got '100000000')" + kGaHelp},
        BadInput{"ga_pareto_generations",
                 {"ga", "--pareto", "{dir}/front.csv", "--pareto-generations", "1000000000"},
                 2,
                 "[error] --pareto-generations: must be an integer in [1, 1000000] (got "
                 "'1000000000')" +
                     kGaHelp},
        BadInput{"ga_memory",
                 {"ga", "--islands", "256", "--population", "100000", "--nodes", "100"},
                 2,
                 "[error] the GA budget needs about 89.2936 GB (islands x population x nodes and "
                 "generations), above the 4 GB limit"},
        // 5: LIM iterations are bounded.
        BadInput{"compare_lim_iterations",
                 {"compare", "--lim-iterations", "100000000"},
                 2,
                 "[error] --lim-iterations: must be an integer in [0, 100000] (got '100000000') "
                 "(see hopper compare --help)"},
        // 6: dt has a lower bound and the rows an upper one; nothing is written.
        BadInput{"dt_tiny",
                 {"simulate", "--dt", "1e-300", "--out", "{dir}/f.csv"},
                 2,
                 "[error] --dt: must be a finite number in [1e-06, 0.1] (got '1e-300') (see hopper "
                 "simulate --help)"},
        BadInput{"too_many_rows",
                 {"simulate", "--hops", "100000", "--dt", "1e-6", "--out", "{dir}/f.csv"},
                 2,
                 "[error] --hops/--dt: 100000 hops sampled every 1e-06 s would give about *"},
        // 7: a failing run leaves no (empty) output file.
        BadInput{"basin_fails",
                 {"basin", "--activation", "{dir}/zero.json", "--grid", "5x5", "--out",
                  "{dir}/basin.csv"},
                 1,
                 "[error] no periodic orbit from y0 = *"},
        // 9: a baseline's type error names the file and the field.
        BadInput{"baseline_field_type",
                 {"compare", "--systems", "constant-linear", "--no-lim", "--activations-dir",
                  "{dir}/bad_baselines", "--out-dir", "{dir}/out"},
                 2,
                 "[error] profile file '{dir}/bad_baselines/asym_constant-linear.json': "
                 "orbit.y_max must be a number in [0, 101] (got the string 'high')",
                 {"out"}},
        // 10: a simulation that falls says so in one line, also under --json and -q.
        BadInput{"fell_json",
                 {"simulate", "--json", "--activation", "{dir}/zero.json", "--out", "{dir}/f.csv"},
                 1,
                 "[error] the simulation ended: fell in hop 1 at t = *",
                 {"f.csv"}},
        BadInput{"fell_quiet",
                 {"-q", "simulate", "--activation", "{dir}/zero.json", "--out", "{dir}/f.csv"},
                 1,
                 "[error] the simulation ended: fell in hop 1 at t = *",
                 {"f.csv"}},
        // 11: --out naming a folder fails before anything is written.
        BadInput{"out_is_folder",
                 {"simulate", "--out", "{dir}"},
                 2,
                 "[error] --out: cannot write '{dir}': it is a folder"},
        // 11: a device that refuses the bytes (/dev/full: ENOSPC) is an error, not a crash.
        BadInput{"out_device_full",
                 {"simulate", "--hops", "3", "--apex-only", "--out", "/dev/full"},
                 2,
                 "[error] cannot write '/dev/full': No space left on device"},
        // 12: bad values and unwritable outputs are caught before the computation.
        BadInput{
            "ga_window",
            {"ga", "--window", "1e308"},
            2,
            "[error] --window: must be a finite number in [0.001, 100] (got '1e308')" + kGaHelp},
        BadInput{"ga_history_path",
                 {"ga", "--history", "{dir}/missing/h.csv"},
                 2,
                 "[error] --history: cannot write '{dir}/missing/h.csv': folder '{dir}/missing' "
                 "does not exist"},
        BadInput{"lim_history_path",
                 {"lim", "--history", "{dir}/missing/h.csv"},
                 2,
                 "[error] --history: cannot write '{dir}/missing/h.csv': folder '{dir}/missing' "
                 "does not exist"},
        BadInput{"returnmap_out_path",
                 {"returnmap", "--out", "{dir}/missing/r.csv"},
                 2,
                 "[error] --out: cannot write '{dir}/missing/r.csv': folder '{dir}/missing' does "
                 "not exist"},
        BadInput{"unwritable_activations_dir",
                 {"compare", "--systems", "hill-hill", "--no-lim", "--regenerate",
                  "--activations-dir", "/proc/hopper-none", "--out-dir", "{dir}/out"},
                 2,
                 "[error] --activations-dir: output folder '/proc/hopper-none' cannot be created "
                 "or is not writable",
                 {"out"}},
        // 13: huge numbers are bad input, printed with at most 6 digits.
        BadInput{"y0_inf",
                 {"symmetric", "--y0", "inf"},
                 2,
                 "[error] --y0: must be a finite number in (0, 1000] (got 'inf') (see hopper "
                 "symmetric --help)"},
        BadInput{"y0_1e308",
                 {"analyze", "--y0", "1e308"},
                 2,
                 "[error] --y0: must be a finite number in (0, 1000] (got '1e308') (see hopper "
                 "analyze --help)"},
        BadInput{"y0_far_above_l0",
                 {"symmetric", "--y0", "500"},
                 2,
                 "[error] --y0: y0 must lie at most 100 m above l0 (got 500 m)"},
        BadInput{
            "kappa_1e308",
            {"analyze", "--activation", "{dir}/kappa_big.json"},
            2,
            "[error] profile file '{dir}/kappa_big.json': activation.kappa must be a number in "
            "[1, 100] (got 1e+308)"},
        // 14: negative seeds and thread counts are refused the same way everywhere.
        BadInput{"seed_ga",
                 {"ga", "--seed", "-1"},
                 2,
                 "[error] --seed: must be an integer in [0, 4294967295] (got '-1')" + kGaHelp},
        BadInput{
            "seed_too_large",
            {"ga", "--seed", "4294967296"},
            2,
            "[error] --seed: must be an integer in [0, 4294967295] (got '4294967296')" + kGaHelp},
        BadInput{"seed_compare",
                 {"compare", "--seed", "-1"},
                 2,
                 "[error] --seed: must be an integer in [0, 4294967295] (got '-1') (see hopper "
                 "compare --help)"},
        BadInput{"threads_compare",
                 {"compare", "--threads", "-2"},
                 2,
                 "[error] --threads: must be an integer in [0, 1024] (got '-2') (see hopper "
                 "compare --help)"},
        BadInput{"threads_basin",
                 {"basin", "--threads", "-1"},
                 2,
                 "[error] --threads: must be an integer in [0, 1024] (got '-1') (see hopper basin "
                 "--help)"},
        BadInput{"threads_ga",
                 {"ga", "--threads", "-1"},
                 2,
                 "[error] --threads: must be an integer in [0, 1024] (got '-1')" + kGaHelp},
        // 15: option-parsing errors are one line with the usual prefix.
        BadInput{"unknown_option",
                 {"simulate", "--bogus"},
                 2,
                 "[error] The following argument was not expected: --bogus (see hopper simulate "
                 "--help)"},
        BadInput{
            "missing_value",
            {"simulate", "--hops"},
            2,
            "[error] --hops: 1 required INT:[1, 100000000] missing (see hopper simulate --help)"},
        BadInput{"option_twice",
                 {"simulate", "--fl", "linear", "--fl", "hill"},
                 2,
                 "[error] --fl: At Most 1 required but received 2 (see hopper simulate --help)"},
        BadInput{"not_a_number",
                 {"lim", "--dim", "two"},
                 2,
                 "[error] --dim: must be an integer in [1, 3] (got 'two') (see hopper lim --help)"},
        BadInput{"unknown_command_garbage",
                 {std::string(300, 'x') + "\x01"},
                 2,
                 "[error] unknown command '" + std::string(80, 'x') + "'... (301 bytes) *"},
        // 16: binary garbage as CSV: the quoted part is clipped.
        BadInput{"garbage_csv",
                 {"analyze", "--activation", "{dir}/garbage.csv"},
                 2,
                 "[error] {dir}/garbage.csv:1: line longer than 4096 bytes (not a CSV text file?): "
                 "'\\x80*"}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

const std::string kSweepHelp = " (see hopper sweep --help)";
const std::string kContinueHelp = " (see hopper continue --help)";
const std::string kSweepGrid = "Fmax=2000:3000:3";

const std::string kAnalyzeHelp = " (see hopper analyze --help)";

// Issue 34: configurations and run records.
INSTANTIATE_TEST_SUITE_P(
    ConfigsAndRecords, HostileInput,
    ::testing::Values(
        // 2: the nesting of a configuration is bounded before CLI11 parses it.
        BadInput{"config_nested_10000_deep",
                 {"--config", "{dir}/nested.toml", "simulate"},
                 2,
                 "[error] --config '{dir}/nested.toml' line 1: TOML table nested 10000 levels "
                 "deep (at most 16) (see hopper simulate --help)"},
        // 3: another command's section is refused, not ignored.
        BadInput{"config_section_of_another_command",
                 {"--config", "{dir}/other_section.toml", "analyze"},
                 2,
                 "[error] --config '{dir}/other_section.toml' line 1: section [simulate] is not "
                 "for hopper analyze (its options would be ignored)" +
                     kAnalyzeHelp},
        // 4: only regular files are read.
        BadInput{"config_dev_zero",
                 {"--config", "/dev/zero", "analyze"},
                 2,
                 "[error] --config: '/dev/zero' is not a regular file (a configuration is a TOML "
                 "file, as --write-config prints)" +
                     kAnalyzeHelp},
        BadInput{
            "config_proc_self_mem",
            {"--config", "/proc/self/mem", "analyze"},
            2,
            "[error] --config: cannot read '/proc/self/mem': Input/output error" + kAnalyzeHelp},
        BadInput{"config_a_folder",
                 {"--config", "{dir}/bad_baselines", "analyze"},
                 2,
                 "[error] --config: '{dir}/bad_baselines' is not a regular file (a configuration "
                 "is a TOML file, as --write-config prints)" +
                     kAnalyzeHelp},
        // 13: a key that is no option: TOML, the line and the key.
        BadInput{"config_key_that_is_no_option",
                 {"--config", "{dir}/unknown_key.toml", "analyze"},
                 2,
                 "[error] --config '{dir}/unknown_key.toml' line 4: TOML key 'no-such-option' in "
                 "[analyze] is not an option of hopper analyze" +
                     kAnalyzeHelp},
        // 17: an option the chosen LIM method does not read is refused.
        BadInput{"lim_dynin_given_resolution",
                 {"lim", "--method", "dynin", "--resolution", "1e-5"},
                 2,
                 "[error] --resolution: not read by --method dynin (it is an option of --method "
                 "verified)"},
        BadInput{"lim_verified_given_iterations",
                 {"lim", "--method", "verified", "--iterations", "100"},
                 2,
                 "[error] --iterations: not read by --method verified (it is an option of "
                 "--method dynin)"},
        BadInput{"lim_dynin_given_max_samples",
                 {"lim", "--max-samples", "1000"},
                 2,
                 "[error] --max-samples: not read by --method dynin (it is an option of "
                 "--method verified)"},
        // 8: a spent sample budget prints the bound on stdout, then exactly one [error] line
        // (-q: a run slower than a second, as under the sanitizers, also shows its progress).
        BadInput{"lim_verified_sample_budget_spent",
                 {"-q", "lim", "--method", "verified", "--dim", "3", "--max-samples", "1000"},
                 1,
                 "[error] verified LIM3: sample budget of 1000 first hops exhausted; the value is "
                 "the radius certified so far"},
        // 15: an empty record folder name is refused, not a run without a record.
        BadInput{"run_dir_empty_name",
                 {"--run-dir", "", "analyze"},
                 2,
                 "[error] --run-dir: must name a folder" + kAnalyzeHelp}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

// Table 1 parameters outside their physical ranges are refused before any work (the
// dynamics would overflow and the run fail as if the muscle were too weak).
INSTANTIATE_TEST_SUITE_P(
    TableOneParameters, HostileInput,
    ::testing::Values(BadInput{"symmetric_mass_1e_minus_300",
                               {"symmetric", "--param", "m=1e-300", "--out", "o.json"},
                               2,
                               "[error] parameter m must lie in [0.001, 10000] kg (got 1e-300)"},
                      BadInput{"symmetric_Fmax_1e308",
                               {"symmetric", "--param", "Fmax=1e308", "--out", "o.json"},
                               2,
                               "[error] parameter Fmax must lie in [1, 1e+06] N (got 1e+308)"},
                      BadInput{
                          "simulate_lopt_outside_its_range",
                          {"simulate", "--param", "lopt=1000", "--hops", "3", "--out", "o.csv"},
                          2,
                          "[error] parameter lopt must lie in [0.01, 100] m (got 1000)"}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

// Issue 18: hostile input on sweep, merge, resume, continue and ga.
INSTANTIATE_TEST_SUITE_P(
    StudiesAndSearches, HostileInput,
    ::testing::Values(
        // 4: thread counts are bounded everywhere (a failed thread start is no crash).
        BadInput{"sweep_threads",
                 {"sweep", "--grid", kSweepGrid, "--threads", "100000", "--out", "{dir}/s.csv"},
                 2,
                 "[error] --threads: must be an integer in [0, 1024] (got '100000')" + kSweepHelp},
        BadInput{
            "continue_threads",
            {"continue", "--threads", "100000"},
            2,
            "[error] --threads: must be an integer in [0, 1024] (got '100000')" + kContinueHelp},
        BadInput{"baselines_threads",
                 {"baselines", "--threads", "-1"},
                 2,
                 "[error] --threads: must be an integer in [0, 1024] (got '-1') (see hopper "
                 "baselines --help)"},
        // 5: the controller options are checked once, up front.
        BadInput{"sweep_y0_nan",
                 {"sweep", "--grid", kSweepGrid, "--y0", "nan", "--out", "{dir}/s.csv"},
                 2,
                 "[error] --y0: must be a finite number in (0, 1000] (got 'nan')" + kSweepHelp},
        BadInput{"sweep_y0_huge",
                 {"sweep", "--grid", kSweepGrid, "--y0", "1e300", "--out", "{dir}/s.csv"},
                 2,
                 "[error] --y0: must be a finite number in (0, 1000] (got '1e300')" + kSweepHelp},
        BadInput{"sweep_y0_far_above_l0",
                 {"sweep", "--grid", kSweepGrid, "--y0", "500", "--out", "{dir}/s.csv"},
                 2,
                 "[error] --y0: the apex height must lie in (l0, l0 + 100 m] at every grid point "
                 "(got 500 m)"},
        BadInput{"sweep_activation_nan",
                 {"sweep", "--grid", kSweepGrid, "--activation", "{dir}/nan.csv", "--out",
                  "{dir}/s.csv"},
                 2,
                 "[error] --activation: {dir}/nan.csv:3: *"},
        // 8: the screening budget is bounded like every LIM budget.
        BadInput{"ga_screen_iterations",
                 {"ga", "--objective", "LIM2", "--screen-iterations", "1,1000000000,1"},
                 2,
                 "[error] --screen-iterations: counts must be integers in [1, 100000] (got "
                 "1000000000)"},
        // 10: a grid too large for memory is refused before anything runs.
        BadInput{"sweep_1e9_points",
                 {"sweep", "--grid", "Fmax=1500:3000:100000", "--grid", "m=70:90:10000", "--yes",
                  "--out", "{dir}/s.csv"},
                 2,
                 "[error] --grid: 1e+09 points in one process would hold about 3000 GB of "
                 "results, above the 4 GB limit: split the grid with --shard K/N (at most "
                 "1.33333e+06 points per shard)"},
        // 13: output paths are checked before the work.
        BadInput{"continue_figures_file",
                 {"continue", "--figures", "{dir}/old.csv"},
                 2,
                 "[error] --figures: '{dir}/old.csv' exists and is not a folder"},
        BadInput{"continue_figures_dev_null",
                 {"continue", "--figures", "/dev/null"},
                 2,
                 "[error] --figures: '/dev/null' exists and is not a folder"},
        BadInput{"ga_pareto_proc",
                 {"ga", "--pareto", "/proc/f.csv", "--no-seeds"},
                 2,
                 "[error] --pareto: cannot write '/proc/f.csv': *"},
        BadInput{"sweep_out_folder",
                 {"sweep", "--grid", kSweepGrid, "--out", "{dir}/bad_baselines"},
                 2,
                 "[error] --out: cannot write '{dir}/bad_baselines': it is a folder"},
        // 14: sweep creates no folders and writes no manifest beside a device.
        BadInput{"sweep_missing_folder",
                 {"sweep", "--grid", kSweepGrid, "--out", "{dir}/missing/sub/s.csv"},
                 2,
                 "[error] --out: cannot write '{dir}/missing/sub/s.csv': folder "
                 "'{dir}/missing/sub' does not exist"},
        BadInput{"sweep_dev_null",
                 {"sweep", "--grid", kSweepGrid, "--out", "/dev/null"},
                 2,
                 "[error] --out: cannot write '/dev/null': a sweep writes its CSV, manifest and "
                 "journal as regular files"},
        BadInput{"sweep_dev_full",
                 {"sweep", "--grid", kSweepGrid, "--out", "/dev/full"},
                 2,
                 "[error] --out: cannot write '/dev/full': a sweep writes its CSV, manifest and "
                 "journal as regular files"},
        BadInput{"merge_dev_null",
                 {"merge", "{dir}/type_points.csv", "--out", "/dev/null"},
                 2,
                 "[error] --out: cannot write '/dev/null': a merged sweep is a CSV and a manifest, "
                 "both regular files"},
        // 15: LIM budgets of sweep and continue are bounded when parsed.
        BadInput{
            "sweep_lim_iterations",
            {"sweep", "--grid", kSweepGrid, "--lim-dim", "2", "--lim-iterations", "1e8", "--out",
             "{dir}/s.csv"},
            2,
            "[error] --lim-iterations: must be an integer in [1, 100000] (got '1e8')" + kSweepHelp},
        BadInput{"continue_lim_iterations",
                 {"continue", "--lim", "--lim-iterations", "100000000"},
                 2,
                 "[error] --lim-iterations: must be an integer in [1, 100000] (got '100000000')" +
                     kContinueHelp},
        // 16: the fixed-point search range has returnmap's bounds.
        BadInput{"sweep_range_zero",
                 {"sweep", "--grid", kSweepGrid, "--range", "0", "1e308", "--out", "{dir}/s.csv"},
                 2,
                 "[error] --range: must be a finite number in (0, 1000] (got '0')" + kSweepHelp},
        BadInput{
            "sweep_range_huge",
            {"sweep", "--grid", kSweepGrid, "--range", "1.01", "1e308", "--out", "{dir}/s.csv"},
            2,
            "[error] --range: must be a finite number in (0, 1000] (got '1e308')" + kSweepHelp},
        BadInput{"sweep_range_below_l0",
                 {"sweep", "--grid", kSweepGrid, "--range", "0.5", "1.2", "--out", "{dir}/s.csv"},
                 2,
                 "[error] --range: the heights must lie above l0 = 1 m at every grid point (apex "
                 "heights are in flight)"},
        // 18: manifest fields of the wrong JSON type are bad input.
        BadInput{"merge_sweep_not_a_string",
                 {"merge", "{dir}/type_sweep.csv", "--out", "{dir}/m.csv"},
                 2,
                 "[error] '{dir}/type_sweep.json': field 'sweep' must be a string"},
        BadInput{"merge_points_not_indices",
                 {"merge", "{dir}/type_points.csv", "--out", "{dir}/m.csv"},
                 2,
                 "[error] '{dir}/type_points.json': field 'points' must be an array of point "
                 "indices"},
        // 19, 20: empty objective lists and unknown algorithms name their option.
        BadInput{"ga_objectives_empty",
                 {"ga", "--objectives", ""},
                 2,
                 "[error] --objectives: name two or more objectives, e.g. P_H,LIM2"},
        BadInput{"ga_pareto_algorithm",
                 {"ga", "--pareto", "{dir}/f.csv", "--pareto-algorithm", "foo"},
                 2,
                 "[error] --pareto-algorithm: unknown multi-objective algorithm 'foo' (expected "
                 "nsga2 or moead)"},
        // 21: huge numbers in messages have at most 6 digits; the range is bounded.
        BadInput{"continue_huge_range",
                 {"continue", "--vary", "Fmax", "--from", "-1e308", "--to", "1e308"},
                 2,
                 "[error] --from: must be a finite number in [-1e+12, 1e+12] (got '-1e308')" +
                     kContinueHelp},
        BadInput{"continue_base_outside",
                 {"continue", "--vary", "Fmax", "--from", "1e11", "--to", "1e12"},
                 2,
                 "[error] --from/--to: the base value Fmax = 2500 must lie in the range [1e+11, "
                 "1e+12]"}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

// 16: a byte-order mark changes nothing.
TEST_F(Scratch, CsvWithAByteOrderMarkReadsLikeWithout) {
  const Finished plain = run_cli({"--json", "simulate", "--activation", "plain.csv", "--hops", "2",
                                  "--dt", "0.01", "--out", "plain_traj.csv"},
                                 dir_);
  const Finished bom = run_cli({"--json", "simulate", "--activation", "bom.csv", "--hops", "2",
                                "--dt", "0.01", "--out", "bom_traj.csv"},
                               dir_);
  EXPECT_EQ(bom.exit_code, plain.exit_code);
  EXPECT_EQ(bom.err, replace_all(plain.err, "plain_traj.csv", "bom_traj.csv"));
  EXPECT_EQ(read_file(dir_ + "/bom_traj.csv"), read_file(dir_ + "/plain_traj.csv"));
  EXPECT_GT(read_file(dir_ + "/bom_traj.csv").size(), 100u);
}

// ---------------------------------------------------------------------------------------
// Interrupted runs: a child stopped mid-run or mid-write leaves the old file or none, and
// (unless SIGKILLed) no temporary; SIGINT/SIGTERM end with 130/143 and one error line.

/// Every stderr line except the last is progress or information; the last matches `error`
/// (a regular expression).
void expect_progress_then_error(const std::string& err, const std::string& error) {
  const auto lines = lines_of(err);
  ASSERT_FALSE(lines.empty());
  EXPECT_TRUE(std::regex_match(lines.back(), std::regex(error))) << err;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i)
    EXPECT_EQ(lines[i].find("[error]"), std::string::npos) << lines[i];
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& f : listing(dir))
    if (f.find(".tmp.") != std::string::npos) out.push_back(f);
  return out;
}

bool temporary_bigger_than(const std::string& dir, std::uintmax_t bytes) {
  for (const auto& f : temporaries(dir)) {
    std::error_code ec;
    if (fs::file_size(dir + "/" + f, ec) > bytes && !ec) return true;
  }
  return false;
}

TEST_F(Scratch, SimulateKilledMidWriteLeavesTheOldFile) {
  std::ofstream(dir_ + "/traj.csv") << "old\n";
  CliChild child({"simulate", "--hops", "5000", "--dt", "1e-4", "--out", "traj.csv"}, dir_);
  ASSERT_TRUE(child.wait_until([&] { return temporary_bigger_than(dir_, 1 << 20); }))
      << child.finish().err;
  child.send(SIGKILL);
  const Finished r = child.finish();
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_EQ(read_file(dir_ + "/traj.csv"), "old\n");
  // Only a SIGKILL leaves the temporary behind: one, under the documented name.
  const auto tmp = temporaries(dir_);
  ASSERT_EQ(tmp.size(), 1u);
  EXPECT_EQ(tmp[0].rfind("traj.csv.tmp.", 0), 0u) << tmp[0];
}

TEST_F(Scratch, SimulateInterruptedMidWriteLeavesTheOldFileAndNoTemporary) {
  std::ofstream(dir_ + "/traj.csv") << "old\n";
  CliChild child({"simulate", "--hops", "5000", "--dt", "1e-4", "--out", "traj.csv"}, dir_);
  ASSERT_TRUE(child.wait_until([&] { return temporary_bigger_than(dir_, 1 << 20); }))
      << child.finish().err;
  child.send(SIGINT);
  const Finished r = child.finish();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  expect_progress_then_error(r.err, R"(\[error\] simulate interrupted after \d+ rows \(SIGINT\); )"
                                    "unfinished outputs were not written");
  EXPECT_EQ(read_file(dir_ + "/traj.csv"), "old\n");
  EXPECT_TRUE(temporaries(dir_).empty());
}

TEST_F(Scratch, LargeBasinShowsProgressAndStopsOnSigint) {
  std::ofstream(dir_ + "/basin.csv") << "old\n";
  CliChild child({"basin", "--grid", "5000x5000", "--out", "basin.csv"}, dir_);
  ASSERT_TRUE(child.wait_until([&] { return child.stderr_contains("basin grid points"); }))
      << child.finish().err;
  child.send(SIGINT);
  const Finished r = child.finish();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  expect_progress_then_error(
      r.err, R"(\[error\] basin interrupted after \d+ of 25000000 grid points \(SIGINT\); )"
             "unfinished outputs were not written");
  EXPECT_EQ(read_file(dir_ + "/basin.csv"), "old\n");
  EXPECT_TRUE(temporaries(dir_).empty());
}

TEST_F(Scratch, BasinKilledLeavesTheOldFile) {
  std::ofstream(dir_ + "/basin.csv") << "old\n";
  CliChild child({"basin", "--grid", "5000x5000", "--out", "basin.csv"}, dir_);
  ASSERT_TRUE(child.wait_until([&] { return child.stderr_contains("basin grid points"); }))
      << child.finish().err;
  child.send(SIGKILL);
  EXPECT_EQ(child.finish().signal, SIGKILL);
  EXPECT_EQ(read_file(dir_ + "/basin.csv"), "old\n");  // written only at the end, atomically
  EXPECT_TRUE(temporaries(dir_).empty());
}

TEST_F(Scratch, LongLimShowsProgressAndStopsOnSigterm) {
  // Linear-Hill at the finest cells: several seconds, well past the progress display's silent
  // first second (constant-linear's 1e5 trajectories take half a second).
  CliChild child({"lim", "--dim", "3", "--iterations", "100000", "--fl", "linear", "--fv", "hill",
                  "--cells", "2000000", "--history", "h.csv"},
                 dir_);
  ASSERT_TRUE(child.wait_until([&] { return child.stderr_contains("LIM3 trajectories"); }))
      << child.finish().err;
  child.send(SIGTERM);
  const Finished r = child.finish();
  EXPECT_EQ(r.exit_code, 143) << r.err;
  expect_progress_then_error(
      r.err, R"(\[error\] LIM3 interrupted after \d+ of 100000 trajectories \(SIGTERM\); )"
             "unfinished outputs were not written");
  EXPECT_EQ(listing(dir_), inputs_);
}

TEST_F(Scratch, GaInterruptedWritesNoHistory) {
  // A small run: the row is about the interrupt. Without a terminal the progress prints a line
  // per 1/40 of the generations, so the first line comes after 100 generations of 8 (~5 s in
  // the sanitizer build, -O0); the 3900 left outlast the SIGINT even in Release.
  CliChild child({"ga", "--generations", "4000", "--population", "8", "--islands", "1", "--history",
                  "h.csv", "--out", "p.json"},
                 dir_);
  ASSERT_TRUE(child.wait_until([&] { return child.stderr_contains("/4000 ("); }))
      << child.finish().err;
  child.send(SIGINT);
  const Finished r = child.finish();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  expect_progress_then_error(
      r.err, R"(\[error\] the GA interrupted after \d+ of 4000 generations \(SIGINT\); )"
             "unfinished outputs were not written");
  EXPECT_EQ(listing(dir_), inputs_);
}

}  // namespace

namespace {

// 17: compare accepts a CSV profile like every other command.
TEST_F(Scratch, CompareAcceptsACsvActivation) {
  const Finished r = run_cli({"-q", "compare", "--systems", "constant-linear", "--no-asymmetric",
                              "--no-lim", "--activation", "plain.csv", "--out-dir", "out"},
                             dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::string csv = read_file(dir_ + "/out/table2.csv");
  EXPECT_NE(csv.find(",plain.csv,y_max,"), std::string::npos) << csv;
}

// 8: two compares writing one folder at once: unique temporaries, both succeed, the files
// are complete and no temporary is left.
TEST_F(Scratch, TwoComparesInOneFolder) {
  const std::vector<std::string> args = {
      // --no-lim: the row is about concurrent writes; four verified LIM3 runs at once would
      // take minutes under the sanitizer build (-O0).
      "-q", "compare", "--systems", "hill-hill", "--no-asymmetric", "--no-lim", "--out-dir", "out"};
  fs::create_directories(dir_ + "/out");
  std::vector<std::unique_ptr<CliChild>> runs;
  for (int i = 0; i < 4; ++i) runs.push_back(std::make_unique<CliChild>(args, dir_));
  for (auto& c : runs) {
    const Finished r = c->finish();
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
  }
  EXPECT_EQ(listing(dir_ + "/out"),
            (std::set<std::string>{"table2.csv", "table2.json", "table2.md"}));
  EXPECT_TRUE(nlohmann::json::parse(read_file(dir_ + "/out/table2.json")).contains("controllers"));
  EXPECT_NE(read_file(dir_ + "/out/table2.md").find("Produced by hopper"), std::string::npos);
}

// compare --regenerate stops the GA of a missing baseline at its next generation on SIGINT:
// exit 130 at once, no baseline file, the previous table2 files kept.
class CompareRegenerate : public Scratch {};

TEST_F(CompareRegenerate, StopsItsGaOnSigintAndWritesNoBaseline) {
  fs::create_directories(dir_ + "/act");
  fs::create_directories(dir_ + "/out");
  std::ofstream(dir_ + "/out/table2.md") << "old\n";
  CliChild child({"compare", "--systems", "constant-linear", "--regenerate", "--activations-dir",
                  "act", "--no-lim", "--out-dir", "out"},
                 dir_);
  ASSERT_TRUE(child.wait_until([&] { return child.stderr_contains("regenerating it"); }, 30))
      << child.finish().err;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // inside the generations
  child.send(SIGINT);
  const auto t0 = std::chrono::steady_clock::now();
  const Finished r = child.finish(30);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const auto lines = lines_of(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(),
            "[error] compare interrupted while regenerating the asymmetric baseline of "
            "constant-linear (SIGINT); unfinished outputs were not written")
      << r.err;
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) { return l.rfind("[error]", 0) == 0; }),
            1)
      << r.err;
  EXPECT_TRUE(fs::is_empty(dir_ + "/act"));
  EXPECT_EQ(listing(dir_ + "/out"), std::set<std::string>{"table2.md"});
  EXPECT_EQ(read_file(dir_ + "/out/table2.md"), "old\n");
}

// 18: compare stopped while scoring leaves the previous table2 files untouched and no
// temporary, whether by SIGINT (exit 130, one line) or SIGKILL.
class CompareStopped : public Scratch, public ::testing::WithParamInterface<int> {};

TEST_P(CompareStopped, LeavesThePreviousFiles) {
  fs::create_directories(dir_ + "/out");
  for (const char* f : {"table2.md", "table2.csv", "table2.json"})
    std::ofstream(dir_ + "/out/" + f) << "old " << f << "\n";
  // Progress stays quiet for the first second, and constant-linear alone can be scored within
  // it: with three systems (scored constant-linear, hill-linear, hill-hill, ~0.9, 1.3 and 3.7 s
  // here) a step line shows before the last one, whose seconds of work the signal then stops.
  CliChild child(
      {"compare", "--systems", "constant-linear,hill-linear,hill-hill", "--no-asymmetric",
       "--threads", "1", "--lim-iterations", "50000", "--out-dir", "out"},
      dir_);
  ASSERT_TRUE(child.wait_until([&] {
    return child.stderr_contains("compare 1/3") || child.stderr_contains("compare 2/3");
  })) << child.finish().err;
  child.send(GetParam());
  const Finished r = child.finish();
  if (GetParam() == SIGKILL) {
    EXPECT_EQ(r.signal, SIGKILL);
  } else {
    EXPECT_EQ(r.exit_code, 130) << r.err;
    expect_progress_then_error(
        r.err, R"(\[error\] compare interrupted while scoring symmetric hill-(linear|hill) )"
               R"(\(SIGINT\); unfinished outputs were not written)");
  }
  for (const char* f : {"table2.md", "table2.csv", "table2.json"})
    EXPECT_EQ(read_file(dir_ + "/out/" + f), std::string("old ") + f + "\n");
  EXPECT_EQ(listing(dir_ + "/out"),
            (std::set<std::string>{"table2.csv", "table2.json", "table2.md"}));
}

INSTANTIATE_TEST_SUITE_P(BySignal, CompareStopped, ::testing::Values(SIGINT, SIGKILL),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(p.param == SIGINT ? "sigint" : "sigkill");
                         });

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------
// Issue 18: sweep journals, merge and output paths that need a real sweep or a special file.

const std::vector<std::string> kSmallSweep = {"-q",        "sweep", "--grid", "Fmax=2000:3000:3",
                                              "--threads", "1"};

std::vector<std::string> small_sweep(std::vector<std::string> extra) {
  std::vector<std::string> args = kSmallSweep;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

void expect_one_error(const Finished& r, int code, const std::string& line) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0], line);
}

/// The fingerprint of the small sweep, from a complete run's manifest.
std::string small_sweep_fingerprint(const std::string& dir) {
  const Finished r = run_cli(small_sweep({"--out", "fp.csv"}), dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string fp = nlohmann::json::parse(read_file(dir + "/fp.json"))["sweep"];
  fs::remove(dir + "/fp.csv");
  fs::remove(dir + "/fp.json");
  return fp;
}

std::string journal_header(const std::string& fingerprint) {
  return R"({"journal":"hopper-sweep","shard":"0/1","sweep":")" + fingerprint + "\"}\n";
}

std::string journal_record(const std::string& point, const std::string& values) {
  return R"({"fixed_points":[],"message":"","point":)" + point + R"(,"status":"no_fixed_point",)" +
         R"("termination":"converged","values":)" + values + "}\n";
}

// 7: --resume checks every journal record against the grid and the shard.
TEST_F(Scratch, ResumeRefusesRecordsOfAnotherGrid) {
  const std::string fp = small_sweep_fingerprint(dir_);
  const std::string journal = dir_ + "/s.csv.journal";
  struct Case {
    std::string record, problem;
  };
  for (const Case& c :
       {Case{journal_record("999", "[2000]"), "point 999 is outside the sweep's 3 points"},
        Case{journal_record("1", "[2500,1,2]"),
             "point 1 has 3 parameter value(s), the grid has 1 axis/axes"},
        Case{journal_record("1", "[2600]"), "point 1 records Fmax = 2600, the grid has 2500"}}) {
    std::ofstream(journal, std::ios::binary) << journal_header(fp) << c.record;
    const Finished r = run_cli(small_sweep({"--out", "s.csv", "--resume"}), dir_);
    expect_one_error(r, 2,
                     "[error] journal 's.csv.journal' line 2: " + c.problem +
                         " (not a record of this sweep; remove the journal or use --force)");
    EXPECT_FALSE(fs::exists(dir_ + "/s.csv"));
  }
  // A record of another shard.
  std::ofstream(journal, std::ios::binary)
      << R"({"journal":"hopper-sweep","shard":"1/2","sweep":")" << fp << "\"}\n"
      << journal_record("0", "[2000]");
  const Finished shard =
      run_cli(small_sweep({"--out", "s.csv", "--resume", "--shard", "1/2"}), dir_);
  EXPECT_EQ(shard.exit_code, 2) << shard.err;
  EXPECT_NE(shard.err.find("point 0 does not belong to shard 1/2"), std::string::npos) << shard.err;
}

// Resume without a journal starts fresh; a fresh run never replaces a journal unless --force.
TEST_F(Scratch, ResumeWithoutJournalStartsFreshAndAJournalIsNeverTruncated) {
  const Finished fresh = run_cli(
      {"sweep", "--grid", "Fmax=2000:3000:3", "--threads", "1", "--resume", "--out", "s.csv"},
      dir_);
  EXPECT_EQ(fresh.exit_code, 0) << fresh.err;
  EXPECT_NE(fresh.err.find("[warning] --resume: no journal '" + std::string("s.csv.journal") +
                           "' yet, starting the sweep from the beginning"),
            std::string::npos)
      << fresh.err;
  EXPECT_EQ(fresh.err.find("[error]"), std::string::npos) << fresh.err;
  const std::string csv = read_file(dir_ + "/s.csv");
  EXPECT_EQ(csv.rfind("# units: point=-, Fmax=N,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\npoint,Fmax,"), std::string::npos) << csv;
  for (const char* point : {"\n0,2000,", "\n1,2500,", "\n2,3000,"})
    EXPECT_NE(csv.find(point), std::string::npos) << csv;

  const std::string stale = "a journal of an earlier run\n";
  std::ofstream(dir_ + "/t.csv.journal") << stale;
  const Finished refused = run_cli(small_sweep({"--out", "t.csv"}), dir_);
  expect_one_error(refused, 2,
                   "[error] journal 't.csv.journal' exists (a killed or still running sweep): add "
                   "--resume to continue it, or --force to start over");
  EXPECT_EQ(read_file(dir_ + "/t.csv.journal"), stale);
  EXPECT_FALSE(fs::exists(dir_ + "/t.csv"));
  const Finished forced = run_cli(small_sweep({"--out", "t.csv", "--force"}), dir_);
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(read_file(dir_ + "/t.csv"), csv);
  EXPECT_FALSE(fs::exists(dir_ + "/t.csv.journal"));
}

// 17: a FIFO at the journal path is refused at once (open() would block).
TEST_F(Scratch, FifoAtTheJournalPathIsRefused) {
  ASSERT_EQ(mkfifo((dir_ + "/s.csv.journal").c_str(), 0644), 0);
  CliChild child(small_sweep({"--out", "s.csv"}), dir_);
  const Finished r = child.finish(60);
  expect_one_error(r, 2,
                   "[error] --out: cannot write 's.csv.journal': a sweep writes its CSV, manifest "
                   "and journal as regular files");
  EXPECT_FALSE(fs::exists(dir_ + "/s.csv"));
}

// 6: merge compares each shard's rows with its manifest: a torn row or a missing row.
TEST_F(Scratch, MergeRefusesTornAndShortShards) {
  ASSERT_EQ(run_cli(small_sweep({"--shard", "0/2", "--out", "a.csv"}), dir_).exit_code, 0);
  ASSERT_EQ(run_cli(small_sweep({"--shard", "1/2", "--out", "b.csv"}), dir_).exit_code, 0);
  ASSERT_EQ(run_cli({"-q", "merge", "a.csv", "b.csv", "--out", "whole.csv"}, dir_).exit_code, 0);
  const std::string a = read_file(dir_ + "/a.csv");
  const auto lines = lines_of(a);
  ASSERT_GE(lines.size(), 3u) << a;  // header and points 0 and 2
  // Cut mid-row: the last row loses its tail.
  std::ofstream(dir_ + "/a.csv", std::ios::binary)
      << a.substr(0, a.size() - lines.back().size() / 2 - 1) << "\n";
  Finished r = run_cli({"merge", "a.csv", "b.csv", "--out", "m.csv"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("fields, the header"), std::string::npos) << r.err;
  // One row more (or less) than the manifest counts, every listed point still present.
  std::ofstream(dir_ + "/a.csv", std::ios::binary) << a << lines.back() << "\n";
  r = run_cli({"merge", "a.csv", "b.csv", "--out", "m.csv"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("rows, its manifest"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/m.csv"));
}

// 13: a file name too long for the temporary beside it is refused before the work.
TEST_F(Scratch, OutputNameTooLongForItsTemporary) {
  const std::string name = std::string(244, 'b') + ".csv";
  const Finished r = run_cli({"basin", "--grid", "5x5", "--out", name}, dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("the file name has 248 bytes, at most 244 are possible"), std::string::npos)
      << r.err;
  EXPECT_EQ(listing(dir_), inputs_);
}

// The default thread count follows the affinity mask and SLURM_CPUS_PER_TASK, and the
// manifest says how many threads ran.
TEST_F(Scratch, DefaultThreadsFollowTheAffinityMaskAndSlurm) {
  cpu_set_t saved;
  ASSERT_EQ(sched_getaffinity(0, sizeof saved, &saved), 0);
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(sched_getcpu() >= 0 ? sched_getcpu() : 0, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);  // the child inherits it
  const Finished pinned =
      run_cli({"--json", "-q", "sweep", "--grid", "Fmax=2000:3000:2", "--out", "p.csv"}, dir_);
  ASSERT_EQ(sched_setaffinity(0, sizeof saved, &saved), 0);
  ASSERT_EQ(pinned.exit_code, 0) << pinned.err;
  EXPECT_EQ(nlohmann::json::parse(pinned.out)["scheduler"], "threads (1)");
  EXPECT_EQ(nlohmann::json::parse(read_file(dir_ + "/p.json"))["scheduler"], "threads (1)");

  setenv("SLURM_CPUS_PER_TASK", "3", 1);
  const Finished slurm =
      run_cli({"--json", "-q", "sweep", "--grid", "Fmax=2000:3000:2", "--out", "q.csv"}, dir_);
  unsetenv("SLURM_CPUS_PER_TASK");
  ASSERT_EQ(slurm.exit_code, 0) << slurm.err;
  EXPECT_EQ(nlohmann::json::parse(slurm.out)["scheduler"], "threads (3)");
  EXPECT_EQ(read_file(dir_ + "/q.csv"), read_file(dir_ + "/p.csv"));
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------
// Issue 34: run records, configurations read from special files, stdout that cannot be
// written.

const std::vector<std::string> kShortSimulate = {"simulate", "--hops", "3", "--apex-only"};

std::vector<std::string> with_run_dir(const std::string& dir, std::vector<std::string> args) {
  args.insert(args.begin(), {"--run-dir", dir});
  return args;
}

void expect_one_line(const Finished& r, int code, const std::string& line) {
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, code) << r.err;
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0], line);
}

class TableOneParameters : public Scratch {};

// The ends of the parameter ranges are still run.
TEST_F(TableOneParameters, AtTheEndsOfTheirRangesStillRun) {
  for (const char* assignment : {"Fmax=1e6", "m=1e-3", "g=0.1"}) {
    const Finished r = run_cli({"-q", "symmetric", "--param", assignment, "--out", "o.json"}, dir_);
    EXPECT_EQ(r.exit_code, 0) << assignment << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir_ + "/o.json")) << assignment;
    fs::remove(dir_ + "/o.json");
  }
}

/// Fixtures naming what the tests below exercise (all a fresh folder, as Scratch).
class RunRecord : public Scratch {};
class ConfigFile : public Scratch {};
class Stdout : public Scratch {};

// 1: a record goes into a new or empty folder; nothing is written through a link in it.
TEST_F(RunRecord, RefusesAFolderWithALinkInsideAndKeepsTheLinkedFile) {
  std::ofstream(dir_ + "/v.txt") << "precious\n";
  for (const char* name : {"stdout.txt", "config.toml", "stderr.txt"}) {
    fs::create_directories(dir_ + "/d");
    fs::create_symlink("../v.txt", dir_ + "/d/" + name);
    const Finished r = run_cli(with_run_dir("d", kShortSimulate), dir_);
    expect_one_line(r, 2,
                    "[error] --run-dir: 'd' is not empty (a record goes into a new or empty "
                    "folder)");
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(read_file(dir_ + "/v.txt"), "precious\n") << name;
    EXPECT_EQ(listing(dir_ + "/d"), std::set<std::string>{name});
    fs::remove_all(dir_ + "/d");
  }
  // The folder itself a link (to an empty folder) is refused too.
  fs::create_directories(dir_ + "/empty");
  fs::create_symlink("empty", dir_ + "/link");
  expect_one_line(run_cli(with_run_dir("link", kShortSimulate), dir_), 2,
                  "[error] --run-dir: 'link' is a symbolic link (a record goes into a new or "
                  "empty folder)");
  EXPECT_TRUE(fs::is_empty(dir_ + "/empty"));
  // An existing empty folder takes a record.
  const Finished ok = run_cli(with_run_dir("empty/", kShortSimulate), dir_);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(listing(dir_ + "/empty"),
            (std::set<std::string>{"command.json", "config.toml", "stderr.txt", "stdout.txt"}));
  EXPECT_EQ(read_file(dir_ + "/empty/stdout.txt"), ok.out);
}

// 7: of runs started at once with the same new folder, exactly one records into it.
TEST_F(RunRecord, OfTwoRunsIntoOneNewFolderOneIsRefused) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    const std::string dir = "r" + std::to_string(attempt);
    CliChild a(with_run_dir(dir, {"analyze"}), dir_);
    CliChild b(with_run_dir(dir, {"analyze"}), dir_);
    const Finished ra = a.finish(60), rb = b.finish(60);
    ASSERT_EQ(std::min(ra.exit_code, rb.exit_code), 0) << ra.err << rb.err;
    const Finished& refused = ra.exit_code == 0 ? rb : ra;
    const Finished& recorded = ra.exit_code == 0 ? ra : rb;
    expect_one_line(refused, 2,
                    "[error] --run-dir: '" + dir +
                        "' already holds a recorded run (command.json); choose a new folder");
    EXPECT_EQ(read_file(dir_ + "/" + dir + "/stdout.txt"), recorded.out);
    EXPECT_EQ(nlohmann::json::parse(read_file(dir_ + "/" + dir + "/command.json"))["exit_status"],
              0);
  }
}

// 14: the replay line is one shell command, whatever the folder's name.
TEST_F(RunRecord, ReplayLineIsShellQuoted) {
  const Finished r = run_cli(with_run_dir("my run's dir", {"analyze"}), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto command = nlohmann::json::parse(read_file(dir_ + "/my run's dir/command.json"));
  EXPECT_EQ(command["replay"], "hopper --config 'my run'\\''s dir/config.toml' analyze");
}

/// Runs in the child: writes beyond `bytes` fail with EFBIG (the signal ignored).
std::function<void()> file_size_limit(rlim_t bytes) {
  return [bytes] {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
  };
}

std::function<void()> stdout_to(const char* device) {
  return [device] {
    const int fd = open(device, O_WRONLY);
    dup2(fd, 1);
  };
}

// 16: a record that cannot start leaves no half record behind.
TEST_F(RunRecord, ThatCannotStartLeavesNothing) {
  // 200 bytes: config.toml (~400) does not fit, the error line on stderr (a file) does.
  CliChild child(with_run_dir("r", kShortSimulate), dir_, file_size_limit(200));
  const Finished r = child.finish(60);
  expect_one_line(r, 2, "[error] --run-dir: cannot write 'r/config.toml': File too large");
  EXPECT_FALSE(fs::exists(dir_ + "/r"));
  EXPECT_EQ(listing(dir_), inputs_);
}

// 6: a record whose stdout copy cannot be written is a failed run.
TEST_F(RunRecord, OnAFullDiskExitsOne) {
  // The trajectory on stdout (~100 KB) does not fit; config.toml and command.json do.
  const std::vector<std::string> args = {"-q", "simulate", "--hops", "3"};
  CliChild child(with_run_dir("r", args), dir_, [] {
    stdout_to("/dev/null")();
    file_size_limit(16384)();
  });
  const Finished r = child.finish(60);
  expect_one_line(r, 1, "[error] --run-dir: cannot write 'r/stdout.txt': File too large");
  const auto command = nlohmann::json::parse(read_file(dir_ + "/r/command.json"));
  EXPECT_EQ(command["exit_status"], 1);
  EXPECT_EQ(read_file(dir_ + "/r/stderr.txt"), r.err);
}

/// The one line of a stdout that could not be written: the reason when the last flush
/// failed, else that an earlier write did (its errno is gone by then).
void expect_stdout_failure(const Finished& r) {
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(std::regex_match(
      lines[0],
      std::regex(
          R"(\[error\] cannot write stdout(: No space left on device| \(a write failed\)))")))
      << lines[0];
}

// 5: stdout that cannot be written is exit 1 with one line.
TEST_F(Stdout, OnAFullDeviceExitsOneWithOneLine) {
  const std::vector<std::string> quiet_simulate = {"-q", "simulate", "--hops", "3", "--apex-only"};
  for (const auto& args : std::vector<std::vector<std::string>>{quiet_simulate,
                                                                {"-q", "simulate", "--hops", "3"},
                                                                {"--json", "analyze"},
                                                                {"returnmap", "--points", "50"},
                                                                {"analyze", "--write-config"}}) {
    CliChild child(args, dir_, stdout_to("/dev/full"));
    expect_stdout_failure(child.finish(60));
  }
  // With a record: the same line, in the record too.
  CliChild child(with_run_dir("r", quiet_simulate), dir_, stdout_to("/dev/full"));
  const Finished r = child.finish(60);
  expect_stdout_failure(r);
  EXPECT_EQ(read_file(dir_ + "/r/stderr.txt"), r.err);
  EXPECT_GT(read_file(dir_ + "/r/stdout.txt").size(), 100u);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir_ + "/r/command.json"))["exit_status"], 1);
}

// 4: a FIFO is refused at once (reading it would block), a file over 1 MB before parsing.
TEST_F(ConfigFile, RefusesAFifoAndAFileOverOneMegabyte) {
  ASSERT_EQ(mkfifo((dir_ + "/fifo.toml").c_str(), 0644), 0);
  CliChild child({"--config", "fifo.toml", "analyze"}, dir_);
  expect_one_line(child.finish(20), 2,
                  "[error] --config: 'fifo.toml' is not a regular file (a configuration is a "
                  "TOML file, as --write-config prints) (see hopper analyze --help)");
  std::ofstream(dir_ + "/big.toml") << "[analyze]\n" << std::string(1 << 20, '#') << "\n";
  expect_one_line(run_cli({"--config", "big.toml", "analyze"}, dir_), 2,
                  "[error] --config: 'big.toml' has 1048587 bytes, more than 1 MB (a "
                  "configuration is a few KB) (see hopper analyze --help)");
}

// 13: a byte-order mark changes nothing.
TEST_F(ConfigFile, WithAByteOrderMarkReadsLikeWithout) {
  const std::string text = "[analyze]\nfl=\"hill\"\nparam=\"m=82\"\n";
  std::ofstream(dir_ + "/plain.toml") << text;
  std::ofstream(dir_ + "/bom.toml") << "\xEF\xBB\xBF" << text;
  const Finished plain = run_cli({"--json", "--config", "plain.toml", "analyze"}, dir_);
  const Finished bom = run_cli({"--json", "--config", "bom.toml", "analyze"}, dir_);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(bom.exit_code, 0) << bom.err;
  auto a = nlohmann::json::parse(plain.out), b = nlohmann::json::parse(bom.out);
  EXPECT_EQ(a["provenance"]["options"]["analyze"]["fl"], "\"hill\"");
  a["provenance"].erase("written_utc");
  b["provenance"].erase("written_utc");
  EXPECT_EQ(a, b);
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------
// Issue 34, items 9 and 10: figures with a gnuplot that hangs or fails (a script of that name
// first on PATH), items 8 and 17: the LIM methods' options.

class Figures : public Scratch {
 protected:
  void SetUp() override {
    Scratch::SetUp();
    path_ = std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin";
    ASSERT_EQ(run_cli({"-q", "symmetric", "--out", "sym.json"}, dir_).exit_code, 0);
    fs::create_directories(dir_ + "/bin");
  }
  void TearDown() override {
    setenv("PATH", path_.c_str(), 1);
    Scratch::TearDown();
  }
  /// Puts a gnuplot running `body` (sh) first on PATH; it appends its pid to gnuplot.pids.
  void install(const std::string& body) {
    const std::string script = dir_ + "/bin/gnuplot";
    std::ofstream(script) << "#!/bin/sh\necho $$ >> " << dir_ << "/gnuplot.pids\n" << body << "\n";
    fs::permissions(script, fs::perms::owner_all);
    setenv("PATH", (dir_ + "/bin:" + path_).c_str(), 1);
  }
  std::vector<pid_t> pids() const {
    std::vector<pid_t> out;
    std::ifstream in(dir_ + "/gnuplot.pids");
    for (pid_t p; in >> p;) out.push_back(p);
    return out;
  }
  std::string path_;
};

const std::vector<std::string> kOwnFigures = {"figures", "--activation", "sym.json", "--format",
                                              "png",     "--out-dir",    "figs"};

std::vector<std::string> figures_with(std::vector<std::string> extra) {
  std::vector<std::string> args = kOwnFigures;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// 10: a gnuplot that fails on every figure is a failed run, and the manifest says so.
TEST_F(Figures, ExitsOneWhenGnuplotFailsAndTheManifestListsTheFigures) {
  install("echo 'gnuplot: broken' >&2\nexit 1");
  const Finished r = run_cli(kOwnFigures, dir_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_progress_then_error(r.err,
                             R"(\[error\] gnuplot failed on 6 figure\(s\), the first fig5_cycles: )"
                             R"(gnuplot exited with status 1 \(see figs/fig5_cycles\.log\); .*)");
  const auto manifest = nlohmann::json::parse(read_file(dir_ + "/figs/manifest.json"));
  EXPECT_EQ(manifest["rendered"], false);
  ASSERT_EQ(manifest["failed"].size(), 6u) << manifest.dump(2);
  EXPECT_EQ(manifest["failed"][0], "fig5_cycles: gnuplot exited with status 1");
  EXPECT_EQ(read_file(dir_ + "/figs/fig5_cycles.log"), "gnuplot: broken\n");
}

// 9: a hung gnuplot is ended after --gnuplot-timeout, each figure a failure.
TEST_F(Figures, EndsAHungGnuplotAfterItsTimeout) {
  install("exec sleep 60");
  const auto t0 = std::chrono::steady_clock::now();
  const Finished r = run_cli(figures_with({"--gnuplot-timeout", "0.2"}), dir_);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_progress_then_error(r.err,
                             R"(\[error\] gnuplot failed on 6 figure\(s\), the first fig5_cycles: )"
                             R"(gnuplot did not finish within 0\.2 s \(ended\) .*)");
  ASSERT_EQ(pids().size(), 6u);
  for (pid_t p : pids()) EXPECT_NE(kill(p, 0), 0) << "gnuplot " << p << " still runs";
}

// 9: SIGTERM ends the run and its gnuplot.
TEST_F(Figures, SigtermEndsTheRunAndItsGnuplot) {
  install("exec sleep 60");
  CliChild child(kOwnFigures, dir_);
  ASSERT_TRUE(child.wait_until([&] { return !pids().empty(); }, 30)) << child.finish().err;
  child.send(SIGTERM);
  const Finished r = child.finish(20);
  EXPECT_EQ(r.exit_code, 143) << r.err;
  expect_progress_then_error(r.err,
                             R"(\[error\] figures interrupted while gnuplot ran fig5_cycles\.gp )"
                             R"(\(SIGTERM\); unfinished outputs were not written)");
  ASSERT_EQ(pids().size(), 1u);
  EXPECT_NE(kill(pids()[0], 0), 0) << "gnuplot still runs";
}

// 17: a recorded verified LIM replays from its configuration (every option is set there, the
// other method's at their defaults).
TEST_F(RunRecord, OfAVerifiedLimReplays) {
  const Finished first =
      run_cli({"--run-dir", "r", "lim", "--method", "verified", "--resolution", "1e-3"}, dir_);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const Finished replay = run_cli({"--config", "r/config.toml", "lim"}, dir_);
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(replay.out, first.out);
}

}  // namespace
