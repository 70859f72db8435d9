// UI-PRMD readers and gzip on the shared files (../shared/real_samples/ui_prmd; skipped with a
// message when absent): the forward kinematics against this test's own computation from the raw
// numbers, the conventions the files were found to follow (camera space, SDK sides, the local
// axis along each bone), the Vicon markers, and gzip read transparently and refused when damaged.

#include "kinframe/io/readers.h"
#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "real_samples.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <zlib.h>

using namespace kinframe;
using namespace kinframe::io;
using kinframe::test::sample;
namespace fs = std::filesystem;

namespace {

// The rows of a (possibly gzipped) comma-separated file, read with zlib directly.
std::vector<std::vector<double>> readCsvRows(const std::string& path) {
    gzFile g = gzopen(path.c_str(), "rb");
    std::string text;
    char buf[4096];
    int n = 0;
    while ((n = gzread(g, buf, sizeof buf)) > 0) {
        text.append(buf, static_cast<size_t>(n));
    }
    gzclose(g);
    std::vector<std::vector<double>> rows;
    std::stringstream lines(text);
    for (std::string l; std::getline(lines, l);) {
        std::vector<double> row;
        std::stringstream fields(l);
        for (std::string f; std::getline(fields, f, ',');) {
            row.push_back(std::strtod(f.c_str(), nullptr));
        }
        if (!row.empty()) {
            rows.push_back(row);
        }
    }
    return rows;
}

// This test's forward kinematics: quaternions composed in the order the dataset documents
// (R = Rz·Rx·Ry per joint, R_j = R_parent·R_local, P_j = P_parent + R_parent·offset), in the
// file's world and centimetres.
struct Fk {
    std::vector<Eigen::Quaterniond> q;
    std::vector<Vec3> p;
};
const int kParent[22] = {-1, 0,  1,  2, 3,  4,  3,  6, 7,  8,  3,
                         10, 11, 12, 0, 14, 15, 16, 0, 18, 19, 20};
Fk forwardKinematics(const std::vector<double>& pos, const std::vector<double>& ang) {
    Fk fk;
    for (int j = 0; j < 22; ++j) {
        const double* a = &ang[static_cast<size_t>(3 * j)];
        const double k = M_PI / 180.0;
        const Eigen::Quaterniond local =
            Eigen::Quaterniond(Eigen::AngleAxisd(a[2] * k, Vec3::UnitZ())) *
            Eigen::Quaterniond(Eigen::AngleAxisd(a[0] * k, Vec3::UnitX())) *
            Eigen::Quaterniond(Eigen::AngleAxisd(a[1] * k, Vec3::UnitY()));
        const Vec3 off(pos[static_cast<size_t>(3 * j)], pos[static_cast<size_t>(3 * j + 1)],
                       pos[static_cast<size_t>(3 * j + 2)]);
        if (kParent[j] < 0) {
            fk.q.push_back(local);
            fk.p.push_back(off);
        } else {
            const auto u = static_cast<size_t>(kParent[j]);
            fk.q.push_back(fk.q[u] * local);
            fk.p.push_back(fk.p[u] + fk.q[u] * off);
        }
    }
    return fk;
}

size_t sdkIndex(const std::string& name) {
    const auto& names = getKinectJointNames();
    return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

} // namespace

TEST(UiPrmd, KinectForwardKinematicsMatchesAnIndependentComputation) {
    const std::string dir = sample("ui_prmd");
    REQUIRE_SAMPLE(dir);
    for (const char* stem : {"m01_s01_e01", "m07_s02_e03", "m10_s05_e10"}) {
        const std::string posPath = dir + "/Kinect/Positions/" + stem + "_positions.txt.gz";
        const std::string angPath = dir + "/Kinect/Angles/" + stem + "_angles.txt.gz";
        EXPECT_EQ(sniffFormat(posPath), "uiprmd-kinect");
        EXPECT_EQ(findUiPrmdPartner(posPath), angPath);
        EXPECT_EQ(findUiPrmdPartner(angPath), posPath);
        auto r = readRecording(posPath);
        ASSERT_TRUE(r.ok()) << r.error().str();
        auto fromAngles = readRecording(angPath); // either file of the pair
        ASSERT_TRUE(fromAngles.ok()) << fromAngles.error().str();
        EXPECT_EQ(fromAngles->samples.size(), r->samples.size());
        const auto pos = readCsvRows(posPath);
        const auto ang = readCsvRows(angPath);
        ASSERT_EQ(r->frameCount(), pos.size());
        ASSERT_EQ(r->labelCount(), 25u);
        EXPECT_TRUE(r->hasOrientations());
        EXPECT_TRUE(r->nominalTimes);
        const Mat3 C = Vec3(-1, 1, -1).asDiagonal();
        // The dataset's points 1, 2, 4-6, 8-10, 12-22 as the SDK's joints.
        const std::vector<std::pair<int, std::string>> map = {
            {0, "SpineBase"},      {1, "SpineMid"},     {3, "SpineShoulder"}, {4, "Neck"},
            {5, "Head"},           {7, "ShoulderLeft"}, {8, "ElbowLeft"},     {9, "WristLeft"},
            {11, "ShoulderRight"}, {12, "ElbowRight"},  {13, "WristRight"},   {14, "HipLeft"},
            {15, "KneeLeft"},      {16, "AnkleLeft"},   {17, "FootLeft"},     {18, "HipRight"},
            {19, "KneeRight"},     {20, "AnkleRight"},  {21, "FootRight"}};
        for (size_t k = 0; k < pos.size(); ++k) {
            const Fk fk = forwardKinematics(pos[k], ang[k]);
            for (const auto& [ui, name] : map) {
                const size_t j = sdkIndex(name);
                const Vec3 want = C * fk.p[static_cast<size_t>(ui)] * 0.01;
                ASSERT_LT((r->at(k, j) - want).norm(), 1e-9)
                    << stem << " " << name << " frame " << k;
                const int parent = kParent[ui];
                const Eigen::Quaterniond bone =
                    parent < 0 ? fk.q[static_cast<size_t>(ui)] : fk.q[static_cast<size_t>(parent)];
                const Mat3 wantR = C * bone.toRotationMatrix();
                const Eigen::Vector4d& q = r->orientations[k * 25 + j];
                const Mat3 gotR = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
                ASSERT_LT((gotR - wantR).norm(), 1e-9) << stem << " " << name;
            }
            for (const char* absent : {"HandLeft", "HandRight", "HandTipLeft", "ThumbLeft",
                                       "HandTipRight", "ThumbRight"}) {
                EXPECT_TRUE(r->isMissing(k, sdkIndex(absent))) << absent;
                EXPECT_FALSE(r->at(k, sdkIndex(absent)).allFinite()) << "absent, never zeros";
            }
        }
    }
}

// What the data say: camera space has y up (the head above the feet), the subject's left at
// smaller x than its right as in the SDK's files (KERAAL's: ShoulderLeft x < ShoulderRight x),
// metres (a median femur of 0.25-0.55 m), and the local axis along each bone of the SDK-sense
// orientation (the parent's frame): +y along the spine and neck, +x along the left arm, −x along
// the right arm, −y along the legs (from hip to ankle), +z along the feet.
TEST(UiPrmd, CameraSpaceSidesUnitsAndTheAxisAlongEachBone) {
    const std::string dir = sample("ui_prmd");
    REQUIRE_SAMPLE(dir);
    int checked = 0, squats = 0;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir + "/Kinect/Positions")) {
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (size_t i = 0; i < files.size(); i += 7) { // every 7th of the shared files
        const fs::directory_entry e(files[i]);
        ++checked;
        auto r = readRecording(e.path().string());
        ASSERT_TRUE(r.ok()) << r.error().str();
        const size_t k = r->frameCount() / 2;
        auto at = [&](const char* n) { return r->at(k, sdkIndex(n)); };
        EXPECT_GT(at("Head").y(), at("AnkleLeft").y() + 0.5) << e.path();
        // The composition order R = Rz·Rx·Ry is what keeps the feet on the floor in a deep
        // squat (m01) while the head goes down; another order (tried: all six) moves the ankles
        // by 0.18-0.44 m on average.
        if (e.path().filename().string().rfind("m01_", 0) == 0) {
            // (the mean distance of the ankle from where it started: the Kinect loses it for a
            // few frames at the bottom of some squats)
            double ankleMove = 0, headDrop = 0;
            for (size_t f = 0; f < r->frameCount(); ++f) {
                ankleMove +=
                    (r->at(f, sdkIndex("AnkleLeft")) - r->at(0, sdkIndex("AnkleLeft"))).norm() /
                    static_cast<double>(r->frameCount());
                headDrop = std::max(headDrop, r->at(0, sdkIndex("Head")).y() -
                                                  r->at(f, sdkIndex("Head")).y());
            }
            EXPECT_LT(ankleMove, 0.15) << e.path(); // 0.03-0.13 m here; other orders 0.18-0.44
            EXPECT_GT(headDrop, 0.2) << e.path();
            ++squats;
        }
        EXPECT_LT(at("ShoulderLeft").x(), at("ShoulderRight").x()) << e.path();
        // The Kinect's bone lengths change from frame to frame (a femur of 0.15-0.47 m in these
        // files): the median over the recording.
        std::vector<double> femur;
        for (size_t f = 0; f < r->frameCount(); ++f) {
            femur.push_back(
                (r->at(f, sdkIndex("KneeLeft")) - r->at(f, sdkIndex("HipLeft"))).norm());
        }
        std::nth_element(femur.begin(), femur.begin() + static_cast<long>(femur.size() / 2),
                         femur.end());
        EXPECT_GT(femur[femur.size() / 2], 0.25) << e.path();
        EXPECT_LT(femur[femur.size() / 2], 0.55) << e.path();
        const std::vector<std::tuple<const char*, const char*, Vec3>> bones = {
            {"SpineBase", "SpineMid", Vec3::UnitY()},
            {"Neck", "Head", Vec3::UnitY()},
            {"ShoulderLeft", "ElbowLeft", Vec3::UnitX()},
            {"ElbowLeft", "WristLeft", Vec3::UnitX()},
            {"ShoulderRight", "ElbowRight", -Vec3::UnitX()},
            {"ElbowRight", "WristRight", -Vec3::UnitX()},
            {"HipLeft", "KneeLeft", -Vec3::UnitY()},
            {"KneeRight", "AnkleRight", -Vec3::UnitY()},
            {"AnkleLeft", "FootLeft", Vec3::UnitZ()}};
        for (const auto& [from, to, axis] : bones) {
            const Eigen::Vector4d& q = r->orientations[k * 25 + sdkIndex(to)];
            const Mat3 R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
            const Vec3 d = (at(to) - at(from)).normalized();
            EXPECT_GT(d.dot(R * axis), 0.999) << e.path() << " " << from << "→" << to;
        }
    }
    EXPECT_GT(checked, 10);
    EXPECT_GT(squats, 2);
}

TEST(UiPrmd, ViconPositionsAreThe39PlugInGaitMarkersInMetres) {
    const std::string path = sample("ui_prmd/Vicon/Positions/m01_s01_e01_positions.txt.gz");
    REQUIRE_SAMPLE(path);
    EXPECT_EQ(sniffFormat(path), "uiprmd-vicon");
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    ASSERT_EQ(r->labelCount(), 39u);
    EXPECT_EQ(r->labels.front(), "LFHD");
    EXPECT_EQ(r->labels.back(), "RTOE");
    const auto rows = readCsvRows(path);
    ASSERT_EQ(r->frameCount(), rows.size());
    for (size_t m = 0; m < 39; ++m) {
        EXPECT_NEAR(r->at(0, m).x(), rows[0][3 * m] * 1e-3, 1e-12);
        EXPECT_NEAR(r->at(0, m).z(), rows[0][3 * m + 2] * 1e-3, 1e-12);
    }
    // z up in the lab: the head markers above the toes.
    EXPECT_GT(r->at(0, 0).z(), r->at(0, 38).z() + 1.0);
    // The angles file beside it is refused with what to open instead.
    const std::string angles = sample("ui_prmd/Vicon/Angles/m01_s01_e01_angles.txt.gz");
    if (fs::exists(angles)) {
        auto a = readRecording(angles);
        ASSERT_FALSE(a.ok());
        EXPECT_NE(a.error().str().find("Vicon positions file"), std::string::npos);
        // It is a table of angle channels: readMotionTable (and `info`) reads it, a row per
        // positions frame, in degrees, its first value as the file has it.
        auto t = readMotionTable(angles);
        ASSERT_TRUE(t.ok()) << t.error().str();
        EXPECT_EQ(t->columns.size(), 117u);
        EXPECT_EQ(t->columns[45], "angle_45");
        EXPECT_EQ(t->rowCount(), r->frameCount());
        EXPECT_TRUE(t->inDegrees);
        EXPECT_DOUBLE_EQ(t->at(0, 0), 2.403870);
        const auto want = readCsvRows(angles);
        ASSERT_EQ(want.size(), t->rowCount());
        for (size_t c = 0; c < 117; ++c) {
            EXPECT_DOUBLE_EQ(t->at(want.size() - 1, c), want.back()[c]) << c;
        }
        EXPECT_DOUBLE_EQ(t->times[1], 0.01);
        EXPECT_FALSE(readMotionTable(path).ok()) << "a positions file is no table of angles";
    }
}

// gzip: a text recording and its gzip copy read the same; a damaged or truncated copy is an
// error naming the file, never a crash or a short recording.
TEST(Gzip, EveryTextReaderReadsGzipAndRefusesDamagedData) {
    const std::string keraal = sample("keraal/G3-Kinect-ELK-P1T1-Unknown-C-0.txt");
    REQUIRE_SAMPLE(keraal);
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/gzip";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ifstream in(keraal, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string gz = dir + "/elk.txt.gz";
    gzFile g = gzopen(gz.c_str(), "wb");
    ASSERT_NE(g, nullptr);
    ASSERT_EQ(gzwrite(g, text.data(), static_cast<unsigned>(text.size())),
              static_cast<int>(text.size()));
    gzclose(g);
    EXPECT_TRUE(isGzipFile(gz));
    EXPECT_FALSE(isGzipFile(keraal));
    auto plain = readRecording(keraal);
    auto packed = readRecording(gz);
    ASSERT_TRUE(plain.ok());
    ASSERT_TRUE(packed.ok()) << packed.error().str();
    EXPECT_EQ(packed->format, plain->format);
    ASSERT_EQ(packed->samples.size(), plain->samples.size());
    for (size_t i = 0; i < plain->samples.size(); ++i) {
        ASSERT_TRUE(packed->samples[i] == plain->samples[i] ||
                    (!packed->samples[i].allFinite() && !plain->samples[i].allFinite()));
    }
    std::ifstream gin(gz, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(gin)),
                            std::istreambuf_iterator<char>());
    const std::string cut = dir + "/cut.txt.gz";
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    auto truncated = readRecording(cut);
    ASSERT_FALSE(truncated.ok());
    EXPECT_NE(truncated.error().str().find("cut.txt.gz"), std::string::npos)
        << truncated.error().str();
    std::string flipped = bytes;
    for (size_t i = 40; i < flipped.size() - 8; i += 97) {
        flipped[i] = static_cast<char>(flipped[i] ^ 0x5a);
    }
    const std::string bad = dir + "/bad.txt.gz";
    std::ofstream(bad, std::ios::binary) << flipped;
    EXPECT_FALSE(readRecording(bad).ok());
}

// A Kinect CSV of a skeleton without hands (as `convert` writes UI-PRMD): state 0 with empty
// coordinates is an absent joint; empty coordinates with a tracked state are an error that
// names the field.
TEST(UiPrmd, KinectCsvEmptyCoordinatesOnlyWithStateZero) {
    const std::string file = sample("ui_prmd/Kinect/Positions/m01_s01_e01_positions.txt.gz");
    REQUIRE_SAMPLE(file);
    auto rec = readRecording(file);
    ASSERT_TRUE(rec.ok()) << rec.error().str();
    const std::string path = (fs::temp_directory_path() / "kinframe_uiprmd_hands.csv").string();
    ASSERT_TRUE(writeKinectCsv(*rec, path).ok());
    std::string text;
    {
        std::ifstream in(path);
        std::stringstream ss;
        ss << in.rdbuf();
        text = ss.str();
    }
    auto back = parseKinectCsv(text, "hands.csv");
    ASSERT_TRUE(back.ok()) << back.error().str();
    const size_t hand = 7; // HandLeft
    ASSERT_EQ(back->labels[hand], "HandLeft");
    for (size_t k = 0; k < back->frameCount(); ++k) {
        EXPECT_TRUE(back->isMissing(k, hand));
    }
    // The first data row's HandLeft written as tracked: refused at that field.
    const size_t row = text.find('\n', text.find('\n') + 1) + 1;
    const size_t at = text.find(",,,,0", row);
    ASSERT_NE(at, std::string::npos);
    std::string bad = text;
    bad.replace(at, 5, ",,,,2");
    auto refused = parseKinectCsv(bad, "hands.csv");
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().line, 3) << refused.error().str();
    EXPECT_NE(refused.error().str().find("a coordinate in metres"), std::string::npos)
        << refused.error().str();
    fs::remove(path);
}
