// Orientations and 6-DoF bodies on the real recordings of ../shared/real_samples: the order of
// the four orientation numbers and the QTM 6D matrix layout, established from the data itself.
//
// - A Kinect v2 joint orientation has its y axis along the bone from the parent joint: with the
//   right order, R(q)·ŷ points from the parent joint to the joint in nearly every sample.
// - A rigid Vicon target turning about a joint moves ⊥ its angular velocity: with the right
//   order (and direction) the world-frame angular velocity ω from consecutive rotations is
//   nearly perpendicular to the target's velocity v; with a wrong one |cos(ω, v)| is that of
//   random directions (median 0.5).
// - A QTM 6D row gives both the matrix Rot[0..8] and the angles Yaw, Pitch, Roll.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/segment_frames.h"
#include "kinframe/util/files.h"
#include "real_samples.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace kinframe;
using namespace kinframe::io;
using kinframe::test::sample;

namespace {

// Kinect v2 joint hierarchy: the parent of each JointType (SpineBase has none).
const int kParent[25] = {-1, 0,  20, 2, 20, 4,  5,  6, 20, 8, 9,  10, 0,
                         12, 13, 14, 0, 16, 17, 18, 1, 7,  6, 11, 10};

Mat3 toMatrix(const Eigen::Vector4d& wxyz) {
    return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
}

double median(std::vector<double> v) {
    if (v.empty()) {
        return NAN;
    }
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// cos of the angle between each joint's R(q)·ŷ and its bone from the parent, over all samples;
// `reorder` maps the stored (w, x, y, z) to the quaternion to test.
std::vector<double>
boneCosines(const Recording& r,
            const std::function<Eigen::Vector4d(const Eigen::Vector4d&)>& reorder) {
    std::vector<double> out;
    for (size_t k = 0; k < r.frameCount(); ++k) {
        for (size_t j = 1; j < 25; ++j) {
            const size_t p = static_cast<size_t>(kParent[j]);
            const Eigen::Vector4d& q = r.orientations[k * 25 + j];
            if (r.isMissing(k, j) || r.isMissing(k, p) || !q.allFinite()) {
                continue;
            }
            const Vec3 bone = r.at(k, j) - r.at(k, p);
            if (bone.norm() < 1e-4) {
                continue;
            }
            out.push_back(toMatrix(reorder(q)).col(1).dot(bone.normalized()));
        }
    }
    return out;
}

const auto kAsStored = [](const Eigen::Vector4d& q) { return q; };

} // namespace

TEST(Orientations, KeraalKinectStoresWxyzNotTheDocumentedXyzw) {
    const auto path = sample("keraal/G3-Kinect-ELK-P1T1-Unknown-C-0.txt");
    REQUIRE_SAMPLE(path);
    EXPECT_EQ(sniffFormat(path), "keraal-kinect");
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 193u);
    EXPECT_EQ(r->labelCount(), 25u);
    ASSERT_EQ(r->orientations.size(), 193u * 25u);
    EXPECT_NEAR(r->at(0, 0).x(), 0.318327, 1e-12);
    // The reader's order (the file's numbers taken as w x y z).
    const auto right = boneCosines(*r, kAsStored);
    ASSERT_GT(right.size(), 3000u);
    EXPECT_GT(median(right), 0.999);
    EXPECT_GT(std::count_if(right.begin(), right.end(), [](double c) { return c > 0.95; }),
              static_cast<long>(0.98 * static_cast<double>(right.size())));
    // The documented x y z w: the same numbers (a b c d) read as w = d, x = a, y = b, z = c.
    const auto documented = boneCosines(
        *r, [](const Eigen::Vector4d& q) { return Eigen::Vector4d(q[3], q[0], q[1], q[2]); });
    EXPECT_LT(median(documented), 0.0);
}

TEST(Orientations, KinectSdkTextStoresXyzw) {
    const auto path = sample("kinect/khokhlova_JointsInfo_withZeros.txt");
    REQUIRE_SAMPLE(path);
    EXPECT_EQ(sniffFormat(path), "kinect-sdk-text");
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    // 402 lines with data, one of them a recorder glitch (several frame numbers in a row).
    EXPECT_EQ(r->frameCount(), 401u);
    ASSERT_FALSE(r->warnings.empty());
    EXPECT_NE(r->warnings.front().find("line 220 (183 fields)"), std::string::npos)
        << r->warnings.front();
    EXPECT_EQ(r->countMissing(0), 209u);                 // the lines recorded with no body tracked
    EXPECT_NEAR(r->times[1] - r->times[0], 0.060, 1e-9); // 50 ms → 110 ms
    const auto right = boneCosines(*r, kAsStored);
    ASSERT_GT(right.size(), 2000u);
    EXPECT_GT(median(right), 0.999);
    const auto asWxyz = boneCosines(
        *r, [](const Eigen::Vector4d& q) { return Eigen::Vector4d(q[1], q[2], q[3], q[0]); });
    EXPECT_LT(median(asWxyz), 0.0);
}

TEST(Orientations, NtuSkeletonStoresWxyz) {
    const auto path = sample("kinect/S001C001P001R001A011.skeleton");
    REQUIRE_SAMPLE(path);
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    ASSERT_EQ(r->orientations.size(), r->frameCount() * 25);
    const auto right = boneCosines(*r, kAsStored);
    ASSERT_GT(right.size(), 1000u);
    EXPECT_GT(median(right), 0.99);
}

TEST(Orientations, KeraalViconTargetsAreXyzwBodyToWorld) {
    const auto path = sample("keraal/G3-Vicon-ELK-P1T1-Unknown-C-0.txt");
    REQUIRE_SAMPLE(path);
    EXPECT_EQ(sniffFormat(path), "keraal-vicon");
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->frameCount(), 385u);
    EXPECT_EQ(r->labelCount(), 17u);
    ASSERT_EQ(r->rotations.size(), 385u * 17u);
    EXPECT_NEAR(r->at(0, 0).x(), 0.672978823, 1e-12); // mm → m
    // Forearms, arms and hands move in this elbow exercise.
    for (size_t target : {0u, 1u, 2u, 3u, 9u, 10u}) {
        std::vector<double> asRead, transposed;
        for (size_t k = 0; k + 2 < r->frameCount(); ++k) {
            const Mat3& R0 = r->rotations[k * 17 + target];
            const Mat3& R1 = r->rotations[(k + 2) * 17 + target];
            const Vec3 v = r->at(k + 2, target) - r->at(k, target);
            if (!R0.allFinite() || !R1.allFinite() || v.norm() < 0.002) {
                continue;
            }
            for (int variant = 0; variant < 2; ++variant) {
                const Mat3 W = variant == 0 ? Mat3(R1 * R0.transpose()) : Mat3(R1.transpose() * R0);
                const Vec3 w(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
                if (w.norm() < 0.02) {
                    continue;
                }
                (variant == 0 ? asRead : transposed)
                    .push_back(std::abs(w.normalized().dot(v.normalized())));
            }
        }
        ASSERT_GT(asRead.size(), 100u) << r->labels[target];
        EXPECT_LT(median(asRead), 0.3) << r->labels[target];
        EXPECT_GT(median(transposed), 0.4) << r->labels[target];
    }
}

TEST(Orientations, Qtm6dMatrixIsColumnByColumnAndMatchesTheAnglesOfItsRow) {
    const auto path = sample("qtm_6d/imusim_stand_6D.tsv");
    REQUIRE_SAMPLE(path);
    EXPECT_EQ(sniffFormat(path), "qtm-6d");
    auto r = readRecording(path);
    ASSERT_TRUE(r.ok()) << r.error().str();
    EXPECT_EQ(r->format, "qtm-6d");
    EXPECT_EQ(r->frameCount(), 513u);
    EXPECT_EQ(r->rateHz, 256.0);
    EXPECT_EQ(r->labels, (std::vector<std::string>{"Upper Leg IMU", "Foot IMU", "Lower Leg IMU"}));
    EXPECT_NEAR(r->at(0, 0).x(), -0.80516156, 1e-12);
    // The angles, read here from the file's own columns (4-6 of each body's 17).
    std::ifstream in(path);
    std::string line;
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        if (!line.empty() &&
            (std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-')) {
            std::vector<double> row;
            std::stringstream ss(line);
            std::string cell;
            while (std::getline(ss, cell, '\t')) {
                row.push_back(cell.empty() || cell == "\r" ? NAN : std::stod(cell));
            }
            rows.push_back(row);
        }
    }
    ASSERT_EQ(rows.size(), 513u);
    const double deg = M_PI / 180;
    double worst = 0, worstTransposed = 0;
    for (size_t k = 0; k < rows.size(); ++k) {
        for (size_t b = 0; b < 3; ++b) {
            const double yaw = rows[k][17 * b + 3] * deg, pitch = rows[k][17 * b + 4] * deg,
                         roll = rows[k][17 * b + 5] * deg;
            const Mat3 fromAngles =
                (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                 Eigen::AngleAxisd(roll, Vec3::UnitX()))
                    .toRotationMatrix();
            const Mat3& R = r->rotations[k * 3 + b];
            ASSERT_TRUE(R.allFinite());
            EXPECT_LT((R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-4);
            worst = std::max(worst, (R - fromAngles).cwiseAbs().maxCoeff());
            worstTransposed =
                std::max(worstTransposed, (Mat3(R.transpose()) - fromAngles).cwiseAbs().maxCoeff());
        }
    }
    EXPECT_LT(worst, 1e-4); // the file's 5 decimals
    EXPECT_GT(worstTransposed, 0.1);
}

TEST(Orientations, BadRowsNameTheirLineAndColumn) {
    std::string kinect;
    for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 25 * 7; ++j) {
            kinect += (j ? " " : "") + std::string(k == 2 && j == 10 ? "x1" : "0.5");
        }
        kinect += "\n";
    }
    auto r = parseKeraalKinect(kinect, "k.txt");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "k.txt");
    EXPECT_EQ(r.error().line, 3);
    EXPECT_NE(r.error().str().find("x1"), std::string::npos) << r.error().str();
    auto v = parseKeraalVicon("1 2 3\n", "v.txt");
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.error().str().find("119 numbers"), std::string::npos) << v.error().str();
    auto q = parseQtmTsv("NO_OF_FRAMES\t1\nFREQUENCY\t100\nBODY_NAMES\tA\n X\n1\t2\t3\n", "q.tsv");
    ASSERT_FALSE(q.ok());
    EXPECT_EQ(q.error().line, 5);
}

// KS (METHODS.md §10): the model's signed axis permutation turns the SDK orientation of each
// segment's distal joint into [η ζ ξ]; on the real files its ζ lies along the segment's
// Kinect two-point n (proximal-pointing) and its reversed sign would not. The twist is left to
// the static alignment (§4.4), so only ζ is judged.
TEST(Orientations, KsAxesPutZetaAlongTheSegmentOnRealFiles) {
    auto model = loadBodyModel(getDefaultModelsDir(), "thesis");
    ASSERT_TRUE(model.ok()) << model.error().str();
    for (const char* file : {"keraal/G3-Kinect-ELK-P1T1-Unknown-C-0.txt",
                             "kinect/khokhlova_JointsInfo_withZeros.txt"}) {
        const auto path = sample(file);
        REQUIRE_SAMPLE(path);
        auto r = readRecording(path);
        ASSERT_TRUE(r.ok()) << r.error().str();
        for (const SegmentDef& seg : model->segments) {
            if (seg.ksJoint < 0) {
                EXPECT_EQ(seg.name, "head"); // the head joint is a leaf: no orientation
                continue;
            }
            std::vector<double> cosines;
            for (size_t k = 0; k < r->frameCount(); ++k) {
                std::vector<Vec3> sample(kKinectWithOrientations, Vec3::Constant(NAN));
                for (size_t j = 0; j < 25; ++j) {
                    sample[j] = r->at(k, j);
                    const Eigen::Vector4d& q = r->orientations[k * 25 + j];
                    if (q.allFinite() && q.norm() > 0.5) {
                        const Mat3 R = toMatrix(q);
                        for (size_t c = 0; c < 3; ++c) {
                            sample[25 + 3 * j + c] = R.col(static_cast<long>(c));
                        }
                    }
                }
                const Mat3 ks = calcKsFrame(seg, sample);
                const Vec3 n = calcTwoPointDirection(seg, sample);
                if (ks.allFinite() && n.allFinite()) {
                    cosines.push_back(ks.col(1).dot(n));
                }
            }
            ASSERT_GT(cosines.size(), 100u) << file << " " << seg.name;
            EXPECT_GT(median(cosines), 0.9) << file << " " << seg.name;
        }
    }
}

// The KinFrame Kinect CSV carries orientations in optional columns Joint.qw/.qx/.qy/.qz (the
// simulator writes them): written and read back, zeros and nan are "none", three of the four
// columns are an error naming the joint.
TEST(Orientations, KinframeKinectCsvRoundTripsOrientationColumns) {
    Recording r;
    r.format = "kinframe-kinect";
    r.labels = getKinectJointNames();
    r.rateHz = 30;
    for (int k = 0; k < 3; ++k) {
        r.times.push_back(k / 30.0);
        for (size_t j = 0; j < 25; ++j) {
            r.samples.emplace_back(0.1 * static_cast<double>(j), 1.0, 2.0 + k);
            r.missing.push_back(0);
            r.states.push_back(2);
            const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * k + 0.01 * static_cast<double>(j),
                                                         Vec3(1, 2, 3).normalized()));
            r.orientations.push_back(j == 9 || j == 17 ? Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())
                                                       : Eigen::Vector4d::Constant(NAN));
        }
    }
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/orient_csv";
    std::filesystem::create_directories(dir);
    ASSERT_TRUE(writeKinectCsv(r, dir + "/k.csv"));
    const auto text = util::readWholeFile(dir + "/k.csv");
    ASSERT_TRUE(text.ok());
    EXPECT_NE(text->find("ElbowRight.qw,ElbowRight.qx,ElbowRight.qy,ElbowRight.qz"),
              std::string::npos);
    EXPECT_EQ(text->find("Head.qw"), std::string::npos); // no orientation, no columns
    auto back = readRecording(dir + "/k.csv");
    ASSERT_TRUE(back.ok()) << back.error().str();
    ASSERT_EQ(back->orientations.size(), 75u);
    for (size_t i = 0; i < 75; ++i) {
        const size_t j = i % 25;
        if (j == 9 || j == 17) {
            EXPECT_NEAR((back->orientations[i] - r.orientations[i]).norm(), 0.0, 1e-4);
        } else {
            EXPECT_FALSE(back->orientations[i].allFinite());
        }
    }
    // Three of the four columns of a joint.
    std::string cut = *text;
    const auto p = cut.find(",ElbowRight.qz");
    ASSERT_NE(p, std::string::npos);
    cut.erase(p, std::string(",ElbowRight.qz").size());
    auto bad = parseKinectCsv(cut, "cut.csv");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().str().find("ElbowRight.qw .qx .qy .qz"), std::string::npos)
        << bad.error().str();
}
