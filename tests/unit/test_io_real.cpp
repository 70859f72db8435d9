// Readers on the real recordings in ../shared/real_samples (skipped with a message when absent).

#include "kinframe/io/recording.h"
#include "real_samples.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace kinframe;
using namespace kinframe::io;

using kinframe::test::sample;

TEST(RealSamples, QualisysTsv) {
    const auto path = sample("qtm_tsv/reiv27_Measurement1.tsv");
    REQUIRE_SAMPLE(path);
    EXPECT_EQ(sniffFormat(path), "qtm-tsv");
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 2000u);
    EXPECT_EQ(r->labelCount(), 15u);
    EXPECT_EQ(r->rateHz, 100.0);
    EXPECT_EQ(r->labels[0], "New 0000");           // names with spaces
    EXPECT_NEAR(r->at(0, 0).x(), 0.819834, 1e-12); // mm → m
    EXPECT_NEAR(r->times[1], 0.01, 1e-12);
}

TEST(RealSamples, TheThreeEb015EncodingsAgree) {
    const auto pi = sample("c3d/btk_Eb015pi.c3d");
    REQUIRE_SAMPLE(pi);
    auto intel = readRecording(pi);
    auto mips = readRecording(sample("c3d/btk_Eb015si.c3d"));
    auto dec = readRecording(sample("c3d/btk_Eb015vr.c3d"));
    ASSERT_TRUE(intel.ok()) << intel.error().str();
    ASSERT_TRUE(mips.ok()) << mips.error().str();
    ASSERT_TRUE(dec.ok()) << dec.error().str();
    for (const auto* r : {&*intel, &*mips, &*dec}) {
        EXPECT_EQ(r->labelCount(), 26u);
        EXPECT_EQ(r->frameCount(), 450u);
        EXPECT_EQ(r->rateHz, 50.0);
    }
    EXPECT_EQ(intel->labels, mips->labels);
    EXPECT_EQ(intel->labels, dec->labels);
    // Same coordinates to the int16 scale (the DEC file stores floats).
    size_t compared = 0;
    for (size_t k = 0; k < intel->frameCount(); ++k) {
        for (size_t j = 0; j < intel->labelCount(); ++j) {
            ASSERT_EQ(intel->isMissing(k, j), mips->isMissing(k, j)) << k << " " << j;
            if (intel->isMissing(k, j)) {
                continue;
            }
            EXPECT_EQ(intel->at(k, j), mips->at(k, j));
            if (!dec->isMissing(k, j)) {
                EXPECT_LT((intel->at(k, j) - dec->at(k, j)).cwiseAbs().maxCoeff(), 1e-3)
                    << k << " " << j;
                ++compared;
            }
        }
    }
    EXPECT_GT(compared, 5000u);
}

TEST(RealSamples, QualisysC3d) {
    const auto path = sample("c3d/ezc3d_Qualisys.c3d");
    REQUIRE_SAMPLE(path);
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->labelCount(), 55u);
    EXPECT_EQ(r->frameCount(), 340u);
    EXPECT_EQ(r->firstFrame, 705);
    EXPECT_EQ(r->rateHz, 200.0);
    // Plausible lab coordinates: within 5 m of the origin.
    for (size_t k = 0; k < r->frameCount(); ++k) {
        for (size_t j = 0; j < r->labelCount(); ++j) {
            if (!r->isMissing(k, j)) {
                ASSERT_LT(r->at(k, j).norm(), 5.0);
            }
        }
    }
}

TEST(RealSamples, TrcFiles) {
    const auto gait = sample("trc/btk_Gait.trc");
    REQUIRE_SAMPLE(gait);
    auto g = readRecording(gait);
    ASSERT_TRUE(g.ok()) << g.error().str();
    EXPECT_EQ(g->labelCount(), 66u);
    EXPECT_EQ(g->frameCount(), 487u);
    EXPECT_EQ(g->rateHz, 100.0);
    for (size_t j = 0; j < g->labelCount(); ++j) {
        EXPECT_TRUE(g->isMissing(0, j)); // the first frame is all empty
    }
    size_t present = 0;
    for (size_t k = 0; k < g->frameCount(); ++k) {
        for (size_t j = 0; j < g->labelCount(); ++j) {
            present += g->isMissing(k, j) ? 0 : 1;
        }
    }
    EXPECT_GT(present, 5000u); // gaps are empty fields, the rest are samples
    auto o = readRecording(sample("trc/opensim_Gait2354_subject01_walk1.trc"));
    ASSERT_TRUE(o.ok()) << o.error().str();
    EXPECT_EQ(o->labelCount(), 41u);
    EXPECT_EQ(o->frameCount(), 151u);
    EXPECT_EQ(o->rateHz, 60.0);
    EXPECT_EQ(o->labels[0], "R.ASIS");
}

TEST(RealSamples, KinectFiles) {
    const auto ntu = sample("kinect/S001C001P001R001A011.skeleton");
    REQUIRE_SAMPLE(ntu);
    for (const auto& path : {ntu, sample("kinect/labanotation_Ges01_wavehand.csv")}) {
        auto r = readRecording(path);
        ASSERT_TRUE(r.ok()) << r.error().str();
        EXPECT_EQ(r->labelCount(), 25u);
        EXPECT_NEAR(r->rateHz, 30.0, 0.5) << path;
        size_t valid = 0;
        for (size_t k = 0; k < r->frameCount(); ++k) {
            for (size_t j = 0; j < 25; ++j) {
                if (!r->isMissing(k, j)) {
                    const Vec3& p = r->at(k, j);
                    EXPECT_GT(p.z(), 0.5) << path; // in front of the sensor, metres
                    EXPECT_LT(p.z(), 6.0) << path;
                    EXPECT_LT(std::abs(p.x()), 2.5);
                    EXPECT_LT(std::abs(p.y()), 2.5);
                    ++valid;
                }
            }
        }
        EXPECT_GT(valid, 25u * 50u) << path;
    }
    EXPECT_EQ(readRecording(ntu)->frameCount(), 82u);
    EXPECT_EQ(readRecording(sample("kinect/labanotation_Ges01_wavehand.csv"))->frameCount(), 154u);
}
