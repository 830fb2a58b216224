#include <gtest/gtest.h>
TEST(Placeholder, ReplaceMe) { EXPECT_TRUE(false) << "not written yet"; }
