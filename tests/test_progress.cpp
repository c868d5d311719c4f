// The one progress renderer of the command line (apps/progress.hpp), driven by an injected
// clock: what it prints, and when, without waiting for real time to pass.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../apps/progress.hpp"

using hopper::cli::Progress;

namespace {

/// A Progress on a fake clock that starts at 100 s, recording every write.
struct Rig {
  double t = 100.0;
  std::vector<std::pair<double, std::string>> writes;  ///< (time since start, text)
  Progress make(std::size_t total, bool terminal, bool enabled = true) {
    return Progress(
        "work", total, enabled, terminal, [this] { return t; },
        [this](const std::string& s) { writes.emplace_back(t - 100.0, s); });
  }
};

}  // namespace

TEST(Progress, WithoutATerminalPrintsAtMostOneLinePerTenSecondsAndAFinalLine) {
  Rig rig;
  {
    Progress p = rig.make(800, false);
    for (int k = 1; k <= 800; ++k) {
      rig.t = 100.0 + k / 16.0;  // 50 s in steps of 1/16 s (exact in binary)
      p.step("item");
    }
  }
  // A first line once the first second is over, then one each 10 s, then the final one.
  ASSERT_EQ(rig.writes.size(), 6u);
  EXPECT_EQ(rig.writes[0].second, "work 16/800 (2 %), 1.0 s, ETA 49 s, item\n");
  EXPECT_DOUBLE_EQ(rig.writes[1].first, 11.0);
  EXPECT_EQ(rig.writes[4].second, "work 656/800 (82 %), 41.0 s, ETA 9 s, item\n");
  EXPECT_EQ(rig.writes[5].second, "work 800/800 (100 %), 50.0 s, item\n");
  for (std::size_t i = 1; i + 1 < rig.writes.size(); ++i)
    EXPECT_GE(rig.writes[i].first - rig.writes[i - 1].first, 10.0);
}

TEST(Progress, WithoutATerminalAFewSecondsGiveAFirstAndAFinalLine) {
  Rig rig;
  Progress p = rig.make(0, false);
  for (int k = 1; k <= 30; ++k) {
    rig.t = 100.0 + 0.125 * k;  // 3.75 s
    p.update(static_cast<std::size_t>(k), 30, "R = 0.1");
  }
  ASSERT_EQ(rig.writes.size(), 2u);
  EXPECT_EQ(rig.writes[0].second, "work 8/30 (27 %), 1.0 s, ETA 3 s, R = 0.1\n");
  EXPECT_EQ(rig.writes[1].second, "work 30/30 (100 %), 3.8 s, R = 0.1\n");
}

TEST(Progress, ARunUnderASecondShowsNothingWithOrWithoutATerminal) {
  for (bool terminal : {false, true}) {
    Rig rig;
    {
      Progress p = rig.make(100, terminal);
      for (int k = 1; k <= 100; ++k) {
        rig.t = 100.0 + k / 128.0;  // 0.78 s
        p.step();
      }
      p.step();  // past the end: still nothing
    }
    EXPECT_TRUE(rig.writes.empty()) << "terminal " << terminal;
  }
}

TEST(Progress, OnATerminalRedrawsABarAfterTheFirstSecondAtMostEveryFifthOfASecond) {
  Rig rig;
  {
    Progress p = rig.make(256, true);
    for (int k = 1; k <= 256; ++k) {
      rig.t = 100.0 + k / 64.0;  // 4 s
      p.step();
    }
  }
  ASSERT_GE(rig.writes.size(), 2u);
  EXPECT_DOUBLE_EQ(rig.writes.front().first, 1.0);  // the first draw: the first second is over
  EXPECT_EQ(rig.writes.front().second.rfind("\rwork [#######.......................] 64/256", 0),
            0u)
      << rig.writes.front().second;
  for (std::size_t i = 1; i + 1 < rig.writes.size(); ++i) {
    EXPECT_GE(rig.writes[i].first - rig.writes[i - 1].first, 0.2);
    EXPECT_EQ(rig.writes[i].second[0], '\r');
  }
  // Redraws at 1 s + k 13/64 s (the first step 0.2 s after the last), up to 3.84 s, then the
  // final bar at 4 s whatever the spacing: 15 + 1.
  EXPECT_EQ(rig.writes.size(), 16u);
  EXPECT_EQ(rig.writes.back().second,
            "\rwork [##############################] 256/256 (100 %), 4.0 s\n");
}

TEST(Progress, AnUnfinishedBarIsEndedWithANewline) {
  Rig rig;
  {
    Progress p = rig.make(10, true);
    rig.t = 102.0;
    p.step();
  }
  ASSERT_EQ(rig.writes.size(), 2u);
  EXPECT_EQ(rig.writes.back().second, "\n");
}

TEST(Progress, DisabledPrintsNothing) {
  Rig rig;
  Progress p = rig.make(4, false, false);
  for (int k = 1; k <= 4; ++k) {
    rig.t = 100.0 + 20.0 * k;
    p.step();
  }
  EXPECT_TRUE(rig.writes.empty());
}
