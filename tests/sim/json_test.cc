#include "sim/json.h"

#include <gtest/gtest.h>

#include <string>

namespace lipmwalk::sim {
namespace {

GTEST_TEST(JsonTest, QuotesAndEscapes) {
  EXPECT_EQ(JsonQuote(""), "\"\"");
  EXPECT_EQ(JsonQuote("scenarios/walk.yaml"), "\"scenarios/walk.yaml\"");
  EXPECT_EQ(JsonQuote("a \"b\" \\ c"), "\"a \\\"b\\\" \\\\ c\"");
  EXPECT_EQ(JsonQuote("line\nnext"), "\"line\\nnext\"");
  EXPECT_EQ(JsonQuote(std::string("tab\there\x01", 9)), "\"tab\\u0009here\\u0001\"");
  EXPECT_EQ(JsonQuote("Röfer µs"), "\"Röfer µs\"");  // UTF-8 passes through
}

}  // namespace
}  // namespace lipmwalk::sim
