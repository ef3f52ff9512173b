// The progress line (src/exec/progress.h): its text, the ETA formula, the terminal's in-place
// line and the log's rate-limited lines, with the stream and the clock injected; and the run
// observer it is installed as (eval::NotifyRunsDone).
#include "exec/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "eval/run_pool.h"

namespace lipmwalk::exec {
namespace {

ProgressState State(std::int64_t done, std::int64_t skipped, std::int64_t total, double elapsed) {
  ProgressState s;
  s.done = done;
  s.skipped = skipped;
  s.total = total;
  s.elapsed_s = elapsed;
  return s;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

GTEST_TEST(ProgressTest, EtaIsTheRemainingRunsOverTheRateOfTheRunsThatRanHere) {
  // 120 of 480 in 60 s: 2 runs/s, 360 to go: 180 s
  EXPECT_DOUBLE_EQ(RunRate(State(120, 0, 480, 60.0)), 2.0);
  EXPECT_DOUBLE_EQ(EtaSeconds(State(120, 0, 480, 60.0)), 180.0);
  // 100 of the 150 done were found finished (a resumed study): 50 ran in 25 s, 2 runs/s; 100 to go
  EXPECT_DOUBLE_EQ(RunRate(State(150, 100, 250, 25.0)), 2.0);
  EXPECT_DOUBLE_EQ(EtaSeconds(State(150, 100, 250, 25.0)), 50.0);
  // nothing ran yet (only skipped ones, or no time passed): no rate, no ETA
  EXPECT_TRUE(std::isnan(RunRate(State(10, 10, 20, 5.0))));
  EXPECT_TRUE(std::isnan(EtaSeconds(State(10, 10, 20, 5.0))));
  EXPECT_TRUE(std::isnan(EtaSeconds(State(0, 0, 20, 0.0))));
  // all done: 0 whatever the rate
  EXPECT_EQ(EtaSeconds(State(20, 20, 20, 5.0)), 0.0);
}

GTEST_TEST(ProgressTest, DurationsReadAsSecondsMinutesOrHours) {
  EXPECT_EQ(FormatDuration(0.4), "0 s");
  EXPECT_EQ(FormatDuration(42.0), "42 s");
  EXPECT_EQ(FormatDuration(180.0), "3 min 00 s");
  EXPECT_EQ(FormatDuration(3599.0), "59 min 59 s");
  EXPECT_EQ(FormatDuration(7620.0), "2 h 07 min");
  EXPECT_EQ(FormatDuration(std::nan("")), "?");
  EXPECT_EQ(FormatDuration(-1.0), "?");
}

GTEST_TEST(ProgressTest, TheLineSaysDoneTotalBestRateAndEta) {
  ProgressState s = State(120, 0, 480, 60.0);
  s.best = 3.41204;
  EXPECT_EQ(FormatProgressLine("lipmwalk-tune", s),
            "lipmwalk-tune: 120 / 480 runs (25 %), best 3.4120, 2 runs/s, ETA 3 min 00 s");
  // the evaluation's total grows by rounds: "+", no best
  ProgressState e = State(96, 0, 110, 60.0);
  e.total_open = true;
  EXPECT_EQ(FormatProgressLine("lipmwalk-eval", e),
            "lipmwalk-eval: 96 / 110+ runs (87 %), 1.6 runs/s, ETA 9 s");
  // resumed: the runs found done are named, and kept out of the rate
  EXPECT_EQ(FormatProgressLine("t", State(150, 100, 250, 25.0)),
            "t: 150 / 250 runs (60 %), 2 runs/s, ETA 50 s, 100 found done");
  // before anything ran: no rate, an unknown ETA
  EXPECT_EQ(FormatProgressLine("t", State(0, 0, 48, 0.0)), "t: 0 / 48 runs (0 %), ETA ?");
  // done: no ETA; 100 % only when all are done (floor)
  EXPECT_EQ(FormatProgressLine("t", State(48, 0, 48, 12.0)), "t: 48 / 48 runs (100 %), 4 runs/s");
  EXPECT_EQ(FormatProgressLine("t", State(479, 0, 480, 479.0)).substr(0, 25),
            "t: 479 / 480 runs (99 %),");
}

GTEST_TEST(ProgressTest, OnATerminalTheLineIsRewrittenInPlaceAtMostFiveTimesASecond) {
  std::ostringstream out;
  double now = 100.0;
  ProgressLine p(out, /*tty=*/true, "t", [&] { return now; });
  p.SetTotal(10, false);  // the first draw
  EXPECT_EQ(out.str(), "\rt: 0 / 10 runs (0 %), ETA ?\x1b[K");
  // three runs within 0.1 s: no redraw (at most every 0.2 s)
  for (int i = 0; i < 3; ++i) {
    now += 0.03;
    p.AddDone(1, true);
  }
  EXPECT_EQ(Count(out.str(), "\r"), 1);
  now = 101.0;  // 1 s after the start: 4 runs, 4 runs/s, 6 to go
  p.AddDone(1, true);
  EXPECT_EQ(Count(out.str(), "\r"), 2);
  EXPECT_NE(out.str().find("\rt: 4 / 10 runs (40 %), 4 runs/s, ETA 2 s\x1b[K"), std::string::npos)
      << out.str();
  EXPECT_EQ(out.str().find('\n'), std::string::npos);  // in place: no line ends yet
  // a message: the line cleared, the message on its own line, the line redrawn below it
  out.str("");
  p.Log("iteration 1/2: best 3.0000");
  EXPECT_EQ(out.str(),
            "\r\x1b[Kiteration 1/2: best 3.0000\n\rt: 4 / 10 runs (40 %), 4 runs/s, ETA 2 s\x1b[K");
  out.str("");
  now = 102.5;
  p.AddDone(6, true);
  p.Finish();
  p.Finish();  // idempotent
  EXPECT_EQ(out.str(),
            "\rt: 10 / 10 runs (100 %), 4 runs/s\x1b[K\rt: 10 / 10 runs (100 %), "
            "4 runs/s\x1b[K\n");
}

GTEST_TEST(ProgressTest, InALogEveryTenPercentOrThirtySecondsAPlainLine) {
  std::ostringstream out;
  double now = 0.0;
  ProgressLine p(out, /*tty=*/false, "t", [&] { return now; });
  p.SetTotal(100, false);
  for (int i = 0; i < 100; ++i) {
    now += 0.1;
    p.AddDone(1, true);
  }
  p.Finish();
  const std::string text = out.str();
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
  // the first line, then one per 10 %: 0, 10, ..., 100; Finish adds nothing new
  EXPECT_EQ(Count(text, "\n"), 11) << text;
  EXPECT_NE(text.find("t: 0 / 100 runs (0 %), ETA ?\n"), std::string::npos) << text;
  EXPECT_NE(text.find("t: 10 / 100 runs (10 %), 10 runs/s, ETA 9 s\n"), std::string::npos) << text;
  EXPECT_NE(text.find("t: 100 / 100 runs (100 %), 10 runs/s\n"), std::string::npos) << text;
  EXPECT_EQ(Count(text, "(50 %)"), 1);

  // slow runs: 1000 runs, one every 5 s: no 10 % step in 100 runs, but a line every 30 s
  std::ostringstream slow;
  now = 0.0;
  ProgressLine q(slow, /*tty=*/false, "t", [&] { return now; });
  q.SetTotal(1000, false);
  for (int i = 0; i < 60; ++i) {  // 300 s
    now += 5.0;
    q.AddDone(1, true);
  }
  EXPECT_EQ(Count(slow.str(), "\n"), 1 + 10) << slow.str();  // the first, then every 30 s
  EXPECT_NE(slow.str().find("t: 6 / 1000 runs (0 %), 0.2 runs/s, ETA 1 h 22 min\n"),
            std::string::npos)
      << slow.str();
  // nothing finished: no line, however long
  now += 100.0;
  q.SetBest(1.0);
  EXPECT_EQ(Count(slow.str(), "\n"), 11);
  q.Finish();  // the best is new: a last line
  EXPECT_EQ(Count(slow.str(), "\n"), 12);
  EXPECT_NE(slow.str().find("best 1.0000"), std::string::npos);
}

GTEST_TEST(ProgressTest, InstalledItCountsTheRunsReportedToTheRunObserver) {
  std::ostringstream out;
  double now = 0.0;
  ProgressLine p(out, false, "t", [&] { return now; });
  InstallProgress(&p, /*batches_add_total=*/true);
  // what eval::RunAll and the executors report: planned batches, runs done, runs found done
  eval::NotifyRunsDone(3, true);
  eval::NotifyRunsDone(2, false);
  EXPECT_EQ(p.State().done, 5);
  EXPECT_EQ(p.State().skipped, 2);
  InstallProgress(nullptr, false);
  eval::NotifyRunsDone(7, true);  // removed: not counted
  EXPECT_EQ(p.State().done, 5);
}

GTEST_TEST(ProgressTest, ScopedItCountsWithinItsScopeAndFinishesTheLine) {
  std::ostringstream out;
  double now = 0.0;
  ProgressLine p(out, /*tty=*/true, "t", [&] { return now; });
  {
    const ScopedProgress installed(&p, /*batches_add_total=*/true);
    eval::NotifyRunsDone(3, true);
    EXPECT_EQ(p.State().done, 3);
    EXPECT_EQ(out.str().find('\n'), std::string::npos);  // on a terminal: rewritten in place
  }
  // finished at the scope's end: the line is closed
  ASSERT_FALSE(out.str().empty());
  EXPECT_EQ(out.str().back(), '\n');
  eval::NotifyRunsDone(7, true);  // removed: not counted
  EXPECT_EQ(p.State().done, 3);
}

}  // namespace
}  // namespace lipmwalk::exec
