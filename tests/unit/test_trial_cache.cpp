// The prepared-trial cache's encoding: every field round-trips bit for bit; a file prepared
// under another signature reads as stale; every truncation and every flipped byte is refused
// with a message, never a crash or a silently different trial.

#include "kinframe/pipeline/trial_cache.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace kinframe;
using namespace kinframe::pipeline;

namespace {

Mat3 rot(double a) {
    return Eigen::AngleAxisd(a, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
}

PreparedTrial makeTrial() {
    PreparedTrial t;
    t.key = "S07/knee_flexion/3";
    t.subject = "S07";
    t.movement = "knee_flexion";
    t.repetition = 3;
    t.subjectIndex = 6;
    t.movementIndex = 8;
    t.excluded = true;
    t.mbEvents = {1.25, 4.5};
    t.kinectEvents = {{1.3, 4.6}, {0.9, 4.2}};
    t.eventsAuto = true;
    t.chosenKinect = 1;
    t.choiceOverridden = true;
    t.kinectCorrelation = {0.91, 0.97};
    for (int i = 0; i < 101 * 11; ++i) {
        t.mbFrames.push_back(rot(0.001 * i));
        t.mbFlags.push_back(static_cast<unsigned>(i % 5));
    }
    for (int i = 0; i < 101 * 25; ++i) {
        t.kinectNorm.emplace_back(0.1 * i, -0.2 * i, i % 7 == 0 ? NAN : 0.3);
    }
    t.quality.mbSamplesFilled = 12;
    t.quality.kinectSamplesFilled = 3;
    t.quality.kinectInferred = 44;
    t.quality.kinectDuplicates = 2;
    t.quality.longGaps = {"RTH2: 0.62 s at 3.10 s"};
    t.quality.warnings = {"a", "", "ünïcode"};
    t.truthPath = "/x/truth.csv";
    t.reference = "anchored to Kinect";
    t.kinectLagS = -0.0035;
    t.lagRefined = true;
    t.restRef.resize(3);
    t.restRef[1].valid = true;
    t.restRef[1].R_tp = rot(0.7);
    t.kinectToMb.R = rot(1.1);
    t.kinectToMb.t = Vec3(1, 2, 3);
    t.kinectToMb.valid = true;
    t.mbFull.t0 = 0.5;
    t.mbFull.samples = 4;
    t.mbFull.points = 2;
    t.mbFull.data.assign(8, Vec3(9, 8, 7));
    t.kinectFull.resize(2);
    t.kinectFull[1].samples = 1;
    t.kinectFull[1].points = 1;
    t.kinectFull[1].data = {Vec3(1, 1, 1)};
    t.bodyLabels = {"thigh", "shank"};
    t.unavailable = {"", "no RANKM, RANKL", ""};
    return t;
}

template <class T> bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

} // namespace

TEST(TrialCache, EveryFieldRoundTrips) {
    const PreparedTrial t = makeTrial();
    const std::string bytes = encodePreparedTrial(t, "sig-1");
    const auto back = decodePreparedTrial(bytes, "sig-1");
    ASSERT_TRUE(back.ok()) << back.error().str();
    EXPECT_EQ(back->key, t.key);
    EXPECT_EQ(back->repetition, 3);
    EXPECT_EQ(back->subjectIndex, 6);
    EXPECT_TRUE(back->excluded);
    EXPECT_EQ(back->kinectEvents, t.kinectEvents);
    EXPECT_TRUE(back->choiceOverridden);
    EXPECT_TRUE(sameBits(back->mbFrames, t.mbFrames));
    EXPECT_EQ(back->mbFlags, t.mbFlags);
    EXPECT_TRUE(sameBits(back->kinectNorm, t.kinectNorm)); // NaNs included
    EXPECT_EQ(back->quality.kinectInferred, 44u);
    EXPECT_EQ(back->quality.warnings, t.quality.warnings);
    EXPECT_EQ(back->reference, t.reference);
    EXPECT_EQ(back->kinectLagS, t.kinectLagS);
    ASSERT_EQ(back->restRef.size(), 3u);
    EXPECT_TRUE(back->restRef[1].valid);
    EXPECT_EQ(back->restRef[1].R_tp, t.restRef[1].R_tp);
    EXPECT_TRUE(std::isnan(back->restRef[0].R_ks(0, 0)));
    EXPECT_EQ(back->kinectToMb.t, t.kinectToMb.t);
    EXPECT_EQ(back->mbFull.samples, 4u);
    EXPECT_TRUE(sameBits(back->mbFull.data, t.mbFull.data));
    EXPECT_EQ(back->kinectFull.size(), 2u);
    EXPECT_EQ(back->bodyLabels, t.bodyLabels);
    EXPECT_EQ(back->unavailable, t.unavailable);
    // Encoding what was decoded gives the same bytes: nothing is lost on the way.
    EXPECT_EQ(encodePreparedTrial(*back, "sig-1"), bytes);
}

TEST(TrialCache, AnotherSignatureIsStale) {
    const std::string bytes = encodePreparedTrial(makeTrial(), "sig-1");
    const auto r = decodePreparedTrial(bytes, "sig-2");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "stale");
    EXPECT_FALSE(decodePreparedSubject(bytes, "sig-1").ok()); // a trial is not a subject
}

TEST(TrialCache, TruncatedOrFlippedFilesAreRefused) {
    const std::string bytes = encodePreparedTrial(makeTrial(), "sig-1");
    for (size_t n = 0; n < bytes.size(); n += 97) {
        const auto r = decodePreparedTrial(std::string_view(bytes).substr(0, n), "sig-1");
        EXPECT_FALSE(r.ok()) << n;
    }
    size_t refused = 0, flips = 0;
    for (size_t i = 0; i < bytes.size(); i += 131) {
        std::string bad = bytes;
        bad[i] = static_cast<char>(bad[i] ^ 0x5a);
        const auto r = decodePreparedTrial(bad, "sig-1");
        refused += r.ok() ? 0 : 1;
        ++flips;
    }
    EXPECT_EQ(refused, flips); // the payload checksum or the header catches every one
}

TEST(TrialCache, SignaturesSeeContentAndBoundaries) {
    EXPECT_NE(Signature().add("ab").add("c").getValue(), Signature().add("a").add("bc").getValue());
    EXPECT_EQ(Signature().add("x").getHex().size(), 16u);
    EXPECT_NE(Signature().add(1.0).getValue(), Signature().add(-1.0).getValue());
    // Long inputs (hashed 32 bytes at a time): every third bit flipped, two words swapped
    // (within a 32-byte block and across blocks) and every length from 60 to 139 give another
    // value.
    std::string block(1000, '\0');
    for (size_t i = 0; i < block.size(); ++i) {
        block[i] = static_cast<char>((i * 131 + 7) % 251);
    }
    const uint64_t whole = Signature().add(block).getValue();
    std::set<uint64_t> seen{whole};
    for (size_t bit = 0; bit < 8 * block.size(); bit += 3) {
        std::string b = block;
        b[bit / 8] = static_cast<char>(b[bit / 8] ^ (1 << (bit % 8)));
        EXPECT_TRUE(seen.insert(Signature().add(b).getValue()).second) << "bit " << bit;
    }
    for (size_t a : {0u, 8u, 16u, 24u, 32u, 200u}) {
        for (size_t c : {8u, 16u, 24u, 40u, 512u}) {
            if (c <= a) {
                continue;
            }
            std::string b = block;
            std::swap_ranges(b.begin() + static_cast<long>(a), b.begin() + static_cast<long>(a + 8),
                             b.begin() + static_cast<long>(c));
            EXPECT_NE(Signature().add(b).getValue(), whole) << "words at " << a << " and " << c;
        }
    }
    for (size_t n = 60; n < 140; ++n) {
        EXPECT_TRUE(
            seen.insert(Signature().add(std::string_view(block).substr(0, n)).getValue()).second)
            << "length " << n;
    }
}
