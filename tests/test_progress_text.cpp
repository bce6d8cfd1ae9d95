// Plain progress lines for batch logs: their text (counts, percent, rate, ETA), the throttle (first line after one
// interval, then at most one per interval, none at t = 0) and the final line, written to a temporary file.
#include "sweep/progress_text.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace vs::test {
namespace {

TEST(ProgressText, DurationsReadAsPeopleWriteThem) {
  EXPECT_EQ(duration_text(0), "0 s");
  EXPECT_EQ(duration_text(42.4), "42 s");
  EXPECT_EQ(duration_text(214), "3 min 34 s");
  EXPECT_EQ(duration_text(7980), "2 h 13 min");
  EXPECT_EQ(duration_text(-3), "0 s");
}

TEST(ProgressText, LineHasCountsPercentRateAndEta) {
  // 12288 of 100000 lanes of 2000 lane-periods in 30 s: 8.19e5 lane-periods/s; 87712 lanes left at 409.6 lanes/s
  // is 214.1 s, rounded up.
  EXPECT_EQ(progress_line(12288, 100000, 30, 2000, "lane-periods"),
            "12288/100000 lanes (12.2%) in 30 s, 8.19e+05 lane-periods/s, ETA 3 min 35 s");
  // Rounded down: only a finished run reads 100.0%.
  EXPECT_EQ(progress_line(99999, 100000, 3000, 1, "lanes"),
            "99999/100000 lanes (99.9%) in 50 min 0 s, 33.3 lanes/s, ETA 1 s");
  EXPECT_EQ(progress_line(0, 100, 31, 1, "lanes"), "0/100 lanes (0.0%) in 31 s, 0 lanes/s, ETA unknown");
  EXPECT_EQ(progress_line(4, 4, 0, 1, "lanes"), "4/4 lanes (100.0%) in 0 s, rate unknown, ETA 0 s");
}

TEST(ProgressText, EtaIsNotZeroFromTheFirstLanes) {
  // One block of 16 lanes done after 0.2 s of a 100000-lane run: about 21 min left.
  EXPECT_EQ(progress_line(16, 100000, 0.2, 1, "lanes"), "16/100000 lanes (0.0%) in 0 s, 80 lanes/s, ETA 20 min 50 s");
  for (int64_t done : {1, 16, 1000, 99999})
    EXPECT_EQ(progress_line(done, 100000, 30, 1, "lanes").find("ETA 0 s"), std::string::npos) << done;
}

TEST(ProgressText, FinalLineSaysDoneOrStopped) {
  EXPECT_EQ(progress_final_line(100000, 100000, 242, 2000, "lane-periods"),
            "100000/100000 lanes (100.0%) in 4 min 2 s, 8.26e+05 lane-periods/s, done");
  EXPECT_EQ(progress_final_line(5000, 100000, 40, 1, "lanes"),
            "5000/100000 lanes (5.0%) in 40 s, 125 lanes/s, stopped");
}

TEST(ProgressThrottle, FirstAfterOneIntervalThenAtMostOnePerInterval) {
  ProgressThrottle t; // 30 s
  EXPECT_EQ(t.interval(), 30);
  EXPECT_FALSE(t.due(0, 100, 0));
  EXPECT_FALSE(t.due(10, 100, 0.5));
  EXPECT_FALSE(t.due(20, 100, 29.9));
  EXPECT_FALSE(t.final_due(29.9));
  EXPECT_TRUE(t.due(30, 100, 30.2));
  EXPECT_FALSE(t.due(31, 100, 30.3));
  EXPECT_FALSE(t.due(50, 100, 60.1)); // 29.9 s after the last line
  EXPECT_TRUE(t.due(51, 100, 60.2));
  EXPECT_FALSE(t.due(100, 100, 200)); // the end: the final line covers it
  EXPECT_EQ(t.lines(), 2);
  EXPECT_TRUE(t.final_due(200));
  ProgressThrottle quick(5);
  EXPECT_FALSE(quick.final_due(4));
  EXPECT_TRUE(quick.final_due(5)); // lasted one interval, no line written
}

/// What a ProgressLog wrote, line by line.
std::vector<std::string> run_log(double interval, double step, double seconds, int64_t total, int64_t finish_at = -1) {
  std::FILE* f = std::tmpfile();
  EXPECT_NE(f, nullptr);
  if (!f) return {};
  {
    ProgressLog log(10, "lane-periods", interval, f);
    const int steps = static_cast<int>(seconds / step + 0.5);
    const int64_t last = finish_at < 0 ? total : finish_at;
    for (int i = 1; i <= steps; ++i) log.update(last * i / steps, total, i * step);
    log.finish();
    log.finish(); // once only
  }
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  std::fclose(f);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(ProgressLog, WritesPlainLinesEveryIntervalAndAFinalOne) {
  // 100 s in steps of 1 s: lines at 30, 60 and 90 s, then the final line.
  const std::vector<std::string> lines = run_log(30, 1, 100, 1000);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "progress: 300/1000 lanes (30.0%) in 30 s, 100 lane-periods/s, ETA 1 min 10 s");
  EXPECT_EQ(lines[1], "progress: 600/1000 lanes (60.0%) in 1 min 0 s, 100 lane-periods/s, ETA 40 s");
  EXPECT_EQ(lines[2], "progress: 900/1000 lanes (90.0%) in 1 min 30 s, 100 lane-periods/s, ETA 10 s");
  EXPECT_EQ(lines[3], "progress: 1000/1000 lanes (100.0%) in 1 min 40 s, 100 lane-periods/s, done");
}

TEST(ProgressLog, ShortRunsWriteNothingAndTheIntervalIsInjectable) {
  EXPECT_TRUE(run_log(30, 0.5, 20, 1000).empty());
  // 2 s interval over 5 s in steps of 0.25 s: lines at 2 and 4 s, then the final line.
  const std::vector<std::string> lines = run_log(2, 0.25, 5, 100);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "progress: 40/100 lanes (40.0%) in 2 s, 200 lane-periods/s, ETA 3 s");
  EXPECT_EQ(lines[1].rfind("progress: 80/100 lanes (80.0%) in 4 s", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2], "progress: 100/100 lanes (100.0%) in 5 s, 200 lane-periods/s, done");
}

TEST(ProgressLog, InterruptedRunEndsWithStopped) {
  // Stopped at 400 of 1000 lanes after 35 s: one line at 30 s, and the final line says stopped.
  const std::vector<std::string> lines = run_log(30, 5, 35, 1000, 400);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "progress: 342/1000 lanes (34.2%) in 30 s, 114 lane-periods/s, ETA 58 s");
  EXPECT_EQ(lines[1], "progress: 400/1000 lanes (40.0%) in 35 s, 114 lane-periods/s, stopped");
}

} // namespace
} // namespace vs::test
