#include "maxinfo/core/progress.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <thread>
#include <vector>

namespace {

using maxinfo::core::format_duration;
using maxinfo::core::Progress;
using ::testing::HasSubstr;

TEST(Progress, LinesModeWritesCounts) {
  std::ostringstream out;
  {
    Progress p("bandit", 10, false, out, Progress::Mode::lines, 0.0);
    p.set_status("best=0.5");
    p.advance(4);
    p.advance(6);
    p.finish();
    p.finish();  // idempotent
  }
  const std::string s = out.str();
  EXPECT_THAT(s, HasSubstr("bandit: 4/10"));
  EXPECT_THAT(s, HasSubstr("(40%)"));
  EXPECT_THAT(s, HasSubstr("best=0.5"));
  EXPECT_THAT(s, HasSubstr("bandit: done 10/10"));
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 3);  // two progress lines, one final line
  EXPECT_EQ(s.find('\r'), std::string::npos);
}

TEST(Progress, LinesModeRespectsTheInterval) {
  std::ostringstream out;
  Progress p("x", 1000, false, out, Progress::Mode::lines, 3600.0);
  for (int i = 0; i < 1000; ++i) p.advance();
  EXPECT_EQ(out.str(), "");  // no interval has passed
  p.finish();
  EXPECT_THAT(out.str(), HasSubstr("done 1000/1000"));
}

TEST(Progress, SilentWritesNothing) {
  std::ostringstream out;
  {
    Progress p("x", 5, true, out, Progress::Mode::bar, 0.0);
    EXPECT_EQ(p.mode(), Progress::Mode::silent);
    p.advance(5);
    p.finish();
  }
  {
    Progress p("y", 5, false, out, Progress::Mode::silent, 0.0);
    p.advance(5);
    p.finish();
    EXPECT_EQ(p.done(), 5);
  }
  EXPECT_EQ(out.str(), "");
}

TEST(Progress, BarModeShowsPercentAndEta) {
  std::ostringstream out;
  Progress p("train", 2000, false, out, Progress::Mode::bar);
  p.advance(900);  // the bar draws at once
  const std::string first = out.str();
  EXPECT_THAT(first, HasSubstr("\rtrain ["));
  EXPECT_THAT(first, HasSubstr("45%"));
  EXPECT_THAT(first, HasSubstr("900/2000"));
  EXPECT_THAT(first, HasSubstr("ETA "));
  EXPECT_THAT(first, HasSubstr("/s"));
  p.advance(1100);
  p.finish();
  EXPECT_THAT(out.str(), HasSubstr("100%"));
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, AutomaticOnAStringStreamIsLines) {
  std::ostringstream out;
  const Progress p("x", 1, false, out);
  EXPECT_EQ(p.mode(), Progress::Mode::lines);
}

TEST(Progress, ConcurrentAdvanceCountsEveryUnit) {
  std::ostringstream out;
  Progress p("x", 40000, false, out, Progress::Mode::lines, 0.0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 10000; ++i) p.advance();
    });
  }
  for (auto& t : threads) t.join();
  p.finish();
  EXPECT_EQ(p.done(), 40000);
  EXPECT_THAT(out.str(), HasSubstr("done 40000/40000"));
}

TEST(Progress, FormatDuration) {
  EXPECT_EQ(format_duration(0), "0:00");
  EXPECT_EQ(format_duration(7.2), "0:07");
  EXPECT_EQ(format_duration(65), "1:05");
  EXPECT_EQ(format_duration(3723), "1:02:03");
  EXPECT_EQ(format_duration(-1), "?");
}

}  // namespace
