// The atomic file writer: the target is either the old or the new file, temporaries never
// outlive a failure, output paths are checked without creating anything.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"

namespace hopper {
namespace {

namespace fs = std::filesystem;

/// A fresh empty folder per test.
std::string scratch(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("atomic_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string contents(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(AtomicFile, ReplacesTheTargetOnlyOnCommit) {
  const std::string dir = scratch("commit"), path = dir + "/out.csv";
  write_file_atomically(path, "old\n");
  {
    AtomicFile f(path);
    f.stream() << "new\n";
    EXPECT_EQ(contents(path), "old\n");  // not yet
    EXPECT_EQ(entries(dir).size(), 2u);  // target + temporary beside it
    EXPECT_EQ(f.temp_path().rfind(dir + "/out.csv.tmp.", 0), 0u) << f.temp_path();
    f.commit();
  }
  EXPECT_EQ(contents(path), "new\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, AnUncommittedFileLeavesTheOldTargetAndNoTemporary) {
  const std::string dir = scratch("abandon"), path = dir + "/out.csv";
  write_file_atomically(path, "old\n");
  try {
    AtomicFile f(path);
    f.stream() << "half a row,";
    throw ComputationError("the computation failed midway");
  } catch (const ComputationError&) {
  }
  EXPECT_EQ(contents(path), "old\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, TwoWritersOfOneTargetUseDifferentTemporaries) {
  const std::string dir = scratch("two"), path = dir + "/table.md";
  AtomicFile a(path), b(path);
  EXPECT_NE(a.temp_path(), b.temp_path());
  a.stream() << "from a\n";
  b.stream() << "from b\n";
  a.commit();
  b.commit();
  EXPECT_EQ(contents(path), "from b\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"table.md"});
}

TEST(AtomicFile, LargeStreamsArriveWhole) {
  const std::string dir = scratch("large"), path = dir + "/big.csv";
  std::string expected;
  {
    AtomicFile f(path);
    for (int i = 0; i < 200000; ++i) {
      const std::string row = std::to_string(i) + ",0.5\n";
      f.stream() << row;
      expected += row;
    }
    f.commit();
  }
  EXPECT_EQ(contents(path), expected);
}

TEST(AtomicFile, CommittedFilesGetTheUsualPermissions) {
  const std::string dir = scratch("mode"), path = dir + "/f.json";
  write_file_atomically(path, "{}\n");
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  const mode_t mask = umask(022);
  umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
}

TEST(AtomicFile, CommitAllRenamesEveryFile) {
  const std::string dir = scratch("set");
  std::vector<AtomicFile> files;
  for (const char* name : {"a.md", "a.csv", "a.json"}) {
    files.emplace_back(dir + "/" + name);
    files.back().stream() << name;
  }
  commit_all(files);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.csv", "a.json", "a.md"}));
  EXPECT_EQ(contents(dir + "/a.json"), "a.json");
}

// /dev/null and named pipes have no file to replace: written directly, left what they are.
TEST(AtomicFile, WritesStreamTargetsDirectly) {
  EXPECT_NO_THROW(check_output_path("/dev/null"));
  EXPECT_NO_THROW(write_file_atomically("/dev/null", "discarded"));
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  const std::string dir = scratch("fifo");
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo);
    std::getline(in, received);
  });
  write_file_atomically(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(received, "through the pipe");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"pipe"}));  // no temporary beside it
}

TEST(CheckOutputPath, RefusesWithoutCreatingAnything) {
  const std::string dir = scratch("check");
  EXPECT_NO_THROW(check_output_path(dir + "/new.csv"));
  EXPECT_NO_THROW(check_output_path("relative_name_in_cwd.csv"));
  EXPECT_THROW(check_output_path(dir), InputError);        // a folder
  EXPECT_THROW(check_output_path(dir + "/"), InputError);  // names a folder
  EXPECT_THROW(check_output_path(dir + "/missing/x.csv"), InputError);
  EXPECT_THROW(check_output_path(""), InputError);
  EXPECT_TRUE(entries(dir).empty());
  try {
    check_output_path(dir + "/missing/x.csv");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AtomicFile(dir + "/missing/x.csv"), InputError);
  EXPECT_TRUE(entries(dir).empty());
}

}  // namespace
}  // namespace hopper
