#include <gtest/gtest.h>
TEST(SysidRecoveryTest, Placeholder) { GTEST_SKIP() << "written once the servo lands"; }
