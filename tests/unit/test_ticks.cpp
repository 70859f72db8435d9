// Nice axis ticks (the plots of the GUI and of `kinframe-cli plot`).

#include "kinframe/util/ticks.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace kinframe;

TEST(Ticks, AnglesGetMultiplesOf45Or15NotOddNumbers) {
    // The example: data 6.7 … 127.5° read 0, 45, 90, 135.
    const NiceTicks a = calcNiceTicks(6.7, 127.5, 4, true);
    EXPECT_EQ(a.step, 45.0);
    EXPECT_EQ(a.lo, 0.0);
    EXPECT_EQ(a.hi, 135.0);
    const NiceTicks b = calcNiceTicks(-12.0, 31.0, 5, true);
    EXPECT_EQ(b.step, 15.0);
    EXPECT_EQ(b.lo, -15.0);
    EXPECT_EQ(b.hi, 45.0);
}

TEST(Ticks, SmallAndGenericRangesUse125Steps) {
    const NiceTicks a = calcNiceTicks(-3.3, 6.8, 5, true); // small angles: 1-2-5 steps
    EXPECT_EQ(a.step, 2.5);
    EXPECT_EQ(a.lo, -5.0);
    EXPECT_EQ(a.hi, 7.5);
    const NiceTicks b = calcNiceTicks(-0.85, 0.51, 4, false);
    EXPECT_DOUBLE_EQ(b.step, 0.5);
    EXPECT_DOUBLE_EQ(b.lo, -1.0);
    EXPECT_DOUBLE_EQ(b.hi, 1.0);
}

TEST(Ticks, EveryRangeIsCoveredWithinTheTickBudget) {
    for (double lo : {-200.0, -7.3, 0.0, 0.001, 12.0}) {
        for (double span : {0.004, 0.9, 13.0, 140.0, 700.0}) {
            for (bool deg : {false, true}) {
                const NiceTicks t = calcNiceTicks(lo, lo + span, 4, deg);
                EXPECT_LE(t.lo, lo + 1e-12);
                EXPECT_GE(t.hi, lo + span - 1e-12);
                EXPECT_LE((t.hi - t.lo) / t.step, 4.0 + 1e-9) << lo << " " << span;
                EXPECT_NEAR(std::remainder(t.lo, t.step), 0.0, 1e-9 * t.step);
            }
        }
    }
    const NiceTicks flat = calcNiceTicks(3.0, 3.0, 4, false);
    EXPECT_LT(flat.lo, 3.0);
    EXPECT_GT(flat.hi, 3.0);
}
