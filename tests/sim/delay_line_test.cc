#include "sim/delay_line.h"

#include <gtest/gtest.h>

namespace lipmwalk::sim {
namespace {

GTEST_TEST(DelayLineTest, WhatGoesInAtCycleKComesOutAtCycleKPlusN) {
  for (int n = 0; n <= 4; ++n) {
    DelayLine<int> line(n, -1);
    EXPECT_EQ(line.delay(), n);
    for (int k = 0; k < 20; ++k) {
      const int out = line.Push(k);
      // the initial value fills the first n cycles
      EXPECT_EQ(out, k >= n ? k - n : -1) << "delay " << n << " cycle " << k;
    }
  }
}

GTEST_TEST(DelayLineTest, FillRestartsTheLine) {
  DelayLine<int> line(2, 0);
  line.Push(5);
  line.Push(6);
  line.Fill(9);
  EXPECT_EQ(line.Push(1), 9);
  EXPECT_EQ(line.Push(2), 9);
  EXPECT_EQ(line.Push(3), 1);
}

GTEST_TEST(DelayLineTest, NextIsWhatTheNextPushReturns) {
  DelayLine<int> none(0, -1);
  EXPECT_EQ(none.Next(), nullptr);  // a delay of 0 returns what it is given
  for (int n = 1; n <= 4; ++n) {
    DelayLine<int> line(n, -1);
    for (int k = 0; k < 20; ++k) {
      ASSERT_NE(line.Next(), nullptr);
      const int next = *line.Next();
      EXPECT_EQ(next, k >= n ? k - n : -1) << "delay " << n << " cycle " << k;
      EXPECT_EQ(line.Push(k), next);
    }
  }
}

}  // namespace
}  // namespace lipmwalk::sim
