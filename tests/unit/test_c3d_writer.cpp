// The C3D writer: bytes fixed by the C3D manual's number formats, round trips in every byte
// order and number type, and the real Eb015 recordings rewritten in the other encodings.

#include "kinframe/io/recording.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace kinframe;
using namespace kinframe::io;

namespace {

Recording twoPoints() {
    Recording r;
    r.format = "test";
    r.rateHz = 100.0;
    r.labels = {"RASI", "LASI"};
    for (int k = 0; k < 5; ++k) {
        r.times.push_back(k / 100.0);
        r.samples.push_back(Vec3(0.1 * k, -0.25, 1.5));
        r.missing.push_back(0);
        r.samples.push_back(k == 2 ? Vec3(Vec3::Constant(NAN)) : Vec3(-0.2, 0.3 * k, 0.9));
        r.missing.push_back(k == 2 ? 1 : 0);
    }
    return r;
}

std::string bytesAt(const std::string& s, size_t at, size_t n) {
    return s.substr(at, n);
}

std::string hex(std::initializer_list<int> b) {
    std::string out;
    for (int v : b) {
        out += static_cast<char>(v);
    }
    return out;
}

} // namespace

TEST(C3dWriter, HeaderNumbersInEachProcessorsFormat) {
    // The header's frame rate (words 11-12) is 100.0: IEEE 0x42C80000, little-endian on Intel,
    // big-endian on MIPS. DEC stores VAX F-floats: 100 = 0.78125 · 2⁷ → exponent 7 + 128 = 0x87,
    // fraction .1001 after the hidden bit → first word 0x43C8, second 0x0000, each word
    // little-endian: C8 43 00 00. The processor byte is the parameter section's fourth.
    const Recording r = twoPoints();
    const struct {
        C3dProcessor p;
        std::string rate;
        int procByte;
    } cases[] = {{C3dProcessor::Intel, hex({0x00, 0x00, 0xC8, 0x42}), 84},
                 {C3dProcessor::Dec, hex({0xC8, 0x43, 0x00, 0x00}), 85},
                 {C3dProcessor::Mips, hex({0x42, 0xC8, 0x00, 0x00}), 86}};
    for (const auto& c : cases) {
        const auto bytes = formatC3d(r, {c.p, true});
        ASSERT_TRUE(bytes.ok());
        EXPECT_EQ(static_cast<unsigned char>((*bytes)[1]), 0x50);
        EXPECT_EQ(bytesAt(*bytes, 20, 4), c.rate) << c.procByte;
        EXPECT_EQ(static_cast<unsigned char>((*bytes)[512 + 3]), c.procByte);
        // Word 2: 2 points; word 5: the last frame, 5.
        const std::string two = c.p == C3dProcessor::Mips ? hex({0, 2}) : hex({2, 0});
        const std::string five = c.p == C3dProcessor::Mips ? hex({0, 5}) : hex({5, 0});
        EXPECT_EQ(bytesAt(*bytes, 2, 2), two);
        EXPECT_EQ(bytesAt(*bytes, 8, 2), five);
        EXPECT_EQ(bytes->size() % 512, 0u);
    }
}

TEST(C3dWriter, RoundTripsInEveryByteOrderAndNumberType) {
    const Recording r = twoPoints();
    for (const auto p : {C3dProcessor::Intel, C3dProcessor::Dec, C3dProcessor::Mips}) {
        for (const bool isFloat : {true, false}) {
            const auto bytes = formatC3d(r, {p, isFloat});
            ASSERT_TRUE(bytes.ok());
            auto back = parseC3d(*bytes, "round-trip.c3d");
            ASSERT_TRUE(back.ok()) << back.error().str();
            EXPECT_EQ(back->labels, r.labels);
            EXPECT_EQ(back->rateHz, 100.0);
            ASSERT_EQ(back->frameCount(), 5u);
            // Float: float precision of millimetres; int16: half the scale (1.5 m / 32,000).
            const double tol = isFloat ? 1e-6 : 0.5 * 1500.0 / 32000.0 * 1e-3 + 1e-9;
            for (size_t k = 0; k < 5; ++k) {
                for (size_t j = 0; j < 2; ++j) {
                    ASSERT_EQ(back->isMissing(k, j), r.isMissing(k, j)) << k << " " << j;
                    if (!r.isMissing(k, j)) {
                        EXPECT_LT((back->at(k, j) - r.at(k, j)).cwiseAbs().maxCoeff(), tol)
                            << static_cast<int>(p) << " " << isFloat;
                    }
                }
            }
        }
    }
}

TEST(C3dWriter, RefusesWhatC3dCannotHold) {
    Recording r = twoPoints();
    r.rateHz = 0;
    EXPECT_FALSE(formatC3d(r).ok());
    Recording none;
    none.rateHz = 100;
    EXPECT_FALSE(formatC3d(none).ok());
}

TEST(C3dWriter, TheRealEb015RewrittenInTheOtherEncodingsReadsAsTheRealOnes) {
    // btk's Eb015 is one recording in three encodings: pi (Intel int16), si (MIPS int16) and vr
    // (DEC float). The Intel one written as MIPS int16 and as DEC float must read as the real
    // files of those encodings do.
    const std::string dir = std::string(KINFRAME_REAL_SAMPLES_DIR) + "/c3d/";
    if (!std::filesystem::exists(dir + "btk_Eb015pi.c3d")) {
        GTEST_SKIP() << "real sample not found: " << dir;
    }
    auto intel = readRecording(dir + "btk_Eb015pi.c3d");
    auto mipsReal = readRecording(dir + "btk_Eb015si.c3d");
    auto decReal = readRecording(dir + "btk_Eb015vr.c3d");
    ASSERT_TRUE(intel.ok() && mipsReal.ok() && decReal.ok());
    auto mips = parseC3d(*formatC3d(*intel, {C3dProcessor::Mips, false}), "mips.c3d");
    auto dec = parseC3d(*formatC3d(*intel, {C3dProcessor::Dec, true}), "dec.c3d");
    ASSERT_TRUE(mips.ok() && dec.ok());
    EXPECT_EQ(mips->labels, mipsReal->labels);
    EXPECT_EQ(dec->labels, decReal->labels);
    size_t compared = 0;
    for (size_t k = 0; k < intel->frameCount(); ++k) {
        for (size_t j = 0; j < intel->labelCount(); ++j) {
            ASSERT_EQ(mips->isMissing(k, j), mipsReal->isMissing(k, j)) << k << " " << j;
            if (mips->isMissing(k, j) || decReal->isMissing(k, j)) {
                continue;
            }
            // Our int16 scale differs from the file's: compare to within both half-scales.
            EXPECT_LT((mips->at(k, j) - mipsReal->at(k, j)).cwiseAbs().maxCoeff(), 1e-4);
            EXPECT_LT((dec->at(k, j) - decReal->at(k, j)).cwiseAbs().maxCoeff(), 1e-3);
            ++compared;
        }
    }
    EXPECT_GT(compared, 5000u);
}
