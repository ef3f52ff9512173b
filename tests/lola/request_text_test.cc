#include "lola/request_text.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace lipmwalk::lola {
namespace {

WalkRequest Parse(const std::string& line, ParseResult expected = ParseResult::kRequest) {
  WalkRequest r;
  std::string error;
  EXPECT_EQ(ParseRequestLine(line, &r, &error), expected) << line << ": " << error;
  return r;
}

GTEST_TEST(RequestTextTest, ParsesEachCommand) {
  WalkRequest r = Parse("speed 0.2 -0.05 0.3");
  EXPECT_EQ(r.mode, WalkRequest::Mode::kSpeed);
  EXPECT_EQ(r.speed.x, 0.2);
  EXPECT_EQ(r.speed.y, -0.05);
  EXPECT_EQ(r.speed.theta, 0.3);

  r = Parse("  target 1 0.5 -1.57 0.5  # comment");
  EXPECT_EQ(r.mode, WalkRequest::Mode::kTarget);
  EXPECT_EQ(r.target.x, 1.0);
  EXPECT_EQ(r.target.theta, -1.57);
  EXPECT_EQ(r.target_speed_ratio, 0.5);

  r = Parse("steps 0.05 0 0  0.05 0 0  0 0 0.3");
  EXPECT_EQ(r.mode, WalkRequest::Mode::kSteps);
  ASSERT_EQ(r.num_steps, 3);
  EXPECT_EQ(r.steps[2].step.theta, 0.3);

  WalkRequest walking = Parse("speed 0.1 0 0");
  std::string error;
  EXPECT_EQ(ParseRequestLine("stand", &walking, &error), ParseResult::kRequest);
  EXPECT_EQ(walking.mode, WalkRequest::Mode::kStand);
  Parse("quit", ParseResult::kQuit);
  Parse("exit", ParseResult::kQuit);
  Parse("", ParseResult::kEmpty);
  Parse("   # only a comment", ParseResult::kEmpty);
}

// Errors leave the request unchanged and say why.
GTEST_TEST(RequestTextTest, HeadKeepsTheWalkAndOffReleasesIt) {
  WalkRequest r = Parse("speed 0.2 0 0");
  std::string error;
  ASSERT_EQ(ParseRequestLine("head 0.5 -0.3", &r, &error), ParseResult::kRequest) << error;
  EXPECT_EQ(r.mode, WalkRequest::Mode::kSpeed);
  EXPECT_EQ(r.speed.x, 0.2);
  EXPECT_TRUE(r.upper_body.head);
  EXPECT_EQ(r.upper_body.head_yaw_rad, 0.5);
  EXPECT_EQ(r.upper_body.head_pitch_rad, -0.3);
  // a new walk command keeps the head
  ASSERT_EQ(ParseRequestLine("stand", &r, &error), ParseResult::kRequest);
  EXPECT_TRUE(r.upper_body.head);
  ASSERT_EQ(ParseRequestLine("head off", &r, &error), ParseResult::kRequest);
  EXPECT_FALSE(r.upper_body.head);
  EXPECT_EQ(r.mode, WalkRequest::Mode::kStand);
  // wrong arity, out of range, not a number: refused, the head as it was
  ASSERT_EQ(ParseRequestLine("head 0.5 -0.3", &r, &error), ParseResult::kRequest);
  for (const char* bad : {"head 0.1", "head 4 0", "head nan 0", "head off now"}) {
    WalkRequest copy = r;
    EXPECT_EQ(ParseRequestLine(bad, &copy, &error), ParseResult::kError) << bad;
    EXPECT_FALSE(error.empty()) << bad;
    EXPECT_EQ(copy.upper_body.head_yaw_rad, 0.5) << bad;
  }
}

GTEST_TEST(RequestTextTest, ErrorsLeaveTheRequestUnchanged) {
  WalkRequest r;
  r.mode = WalkRequest::Mode::kSpeed;
  r.speed = {0.1, 0.0, 0.0};
  const char* bad[] = {"speed 0.1 0",     "speed a b c", "target 1 0",     "target 1 0 0 1.5",
                       "target 1 0 0 0",  "steps 1 0",   "stand now",      "walk 1 2 3",
                       "speed 0.1 0 nan", "quit 1",      "speed 0.1 0 0 0"};
  for (const char* line : bad) {
    std::string error;
    EXPECT_EQ(ParseRequestLine(line, &r, &error), ParseResult::kError) << line;
    EXPECT_FALSE(error.empty()) << line;
    EXPECT_EQ(r.mode, WalkRequest::Mode::kSpeed);
    EXPECT_EQ(r.speed.x, 0.1);
  }
  std::string many = "steps";
  for (int k = 0; k <= kMaxRequestedSteps; ++k) many += " 0.01 0 0";
  std::string error;
  EXPECT_EQ(ParseRequestLine(many, &r, &error), ParseResult::kError);
}

// Issue 11: `target 1e308 1e308 0` was accepted. Non-finite numbers and values beyond the sanity
// bounds (RequestTextLimits) are refused with a message that names the value; the request stays.
GTEST_TEST(RequestTextTest, RejectsNonFiniteAndAbsurdValues) {
  WalkRequest r;
  r.mode = WalkRequest::Mode::kSpeed;
  r.speed = {0.1, 0.0, 0.0};
  const char* bad[] = {"target 1e308 1e308 0", "target 0 0 1e308",       "target 25 0 0",
                       "target nan 0 0",       "target 1 0 inf",         "speed nan 0 0",
                       "speed inf 0 0",        "speed -inf 0 0",         "speed 1e309 0 0",
                       "speed 10 0 0",         "speed 0 -1.5 0",         "speed 0 0 6",
                       "speed 0 0 1e308",      "steps 1e308 0 0",        "steps 0.05 0 0 0 0.5 0",
                       "steps 0 0 4",          "steps 0.05 0 0 nan 0 0", "target 1 0 0 nan"};
  for (const char* line : bad) {
    std::string error;
    EXPECT_EQ(ParseRequestLine(line, &r, &error), ParseResult::kError) << line;
    EXPECT_FALSE(error.empty()) << line;
    EXPECT_EQ(r.mode, WalkRequest::Mode::kSpeed) << line;
    EXPECT_EQ(r.speed.x, 0.1) << line;
  }
  std::string error;
  ParseRequestLine("target 1e308 1e308 0", &r, &error);
  EXPECT_NE(error.find("X = 1e+308 m is out of range"), std::string::npos) << error;
  ParseRequestLine("speed nan 0 0", &r, &error);
  EXPECT_NE(error.find("not a finite number: 'nan'"), std::string::npos) << error;
  // the bounds themselves are accepted (|value| <= bound)
  WalkRequest ok;
  EXPECT_EQ(ParseRequestLine("speed 1 -1 -5", &ok, &error), ParseResult::kRequest) << error;
  EXPECT_EQ(ParseRequestLine("target -20 20 6.2832", &ok, &error), ParseResult::kRequest) << error;
  EXPECT_EQ(ParseRequestLine("steps 0.3 -0.3 3.1416", &ok, &error), ParseResult::kRequest) << error;
}

// A repeated target or step list gets a new id, so the engine walks it again.
GTEST_TEST(RequestTextTest, RepeatedTargetGetsANewId) {
  WalkRequest r;
  std::string error;
  ASSERT_EQ(ParseRequestLine("target 1 0 0", &r, &error), ParseResult::kRequest);
  const std::uint32_t first = r.id;
  ASSERT_EQ(ParseRequestLine("target 1 0 0", &r, &error), ParseResult::kRequest);
  EXPECT_EQ(r.id, first + 1);
  ASSERT_EQ(ParseRequestLine("steps 0.05 0 0", &r, &error), ParseResult::kRequest);
  EXPECT_EQ(r.id, first + 2);
}

// FormatRequest writes what ParseRequestLine reads: parse(format(r)) reproduces r.
GTEST_TEST(RequestTextTest, FormatParsesBack) {
  const char* lines[] = {"stand", "speed 0.25 -0.1 0.5", "target 1.5 -0.25 3.125 0.75",
                         "steps 0.05 0.01 0 -0.03 0 0.2"};
  for (const char* line : lines) {
    const WalkRequest r = Parse(line);
    EXPECT_EQ(FormatRequest(r), line);
    WalkRequest again = r;
    std::string error;
    ASSERT_EQ(ParseRequestLine(FormatRequest(r), &again, &error), ParseResult::kRequest);
    EXPECT_EQ(again.mode, r.mode);
    EXPECT_EQ(again.speed.x, r.speed.x);
    EXPECT_EQ(again.target.y, r.target.y);
    EXPECT_EQ(again.num_steps, r.num_steps);
  }
}

// The mailbox hands over the latest request with a generation per Post; TryFetch never waits.
GTEST_TEST(RequestTextTest, Mailbox) {
  RequestMailbox box;
  WalkRequest r;
  std::uint64_t generation = 99;
  ASSERT_TRUE(box.TryFetch(&r, &generation));
  EXPECT_EQ(generation, 0u);
  EXPECT_EQ(r.mode, WalkRequest::Mode::kStand);
  std::thread writer([&] {
    for (int k = 0; k < 1000; ++k) {
      WalkRequest w;
      w.mode = WalkRequest::Mode::kSpeed;
      w.speed.x = k;
      box.Post(w);
    }
  });
  std::uint64_t last = 0;
  for (int k = 0; k < 1000; ++k) {
    if (box.TryFetch(&r, &generation)) {
      EXPECT_GE(generation, last);  // generations never go back
      last = generation;
    }
  }
  writer.join();
  ASSERT_TRUE(box.TryFetch(&r, &generation));
  EXPECT_EQ(generation, 1000u);
  EXPECT_EQ(r.speed.x, 999.0);
}

}  // namespace
}  // namespace lipmwalk::lola
