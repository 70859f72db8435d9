#include "kinframe/util/result.h"

#include <gtest/gtest.h>

using namespace kinframe;

TEST(Result, ErrorNamesFileLineColumn) {
    Error e;
    e.file = "a.tsv";
    e.line = 12;
    e.column = 7;
    e.expected = "a number";
    e.found = "\"abc\"";
    EXPECT_EQ(e.str(), "a.tsv:12:7: expected a number, found \"abc\"");
}

TEST(Result, ValueAndErrorAccess) {
    Result<int> good = 3;
    ASSERT_TRUE(good.ok());
    EXPECT_EQ(*good, 3);
    Result<int> bad = makeError("broken", "f.csv");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().str(), "f.csv: broken");
    EXPECT_THROW((void)bad.value(), std::logic_error);
}
