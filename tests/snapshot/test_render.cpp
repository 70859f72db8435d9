// Snapshot tests of the offscreen 3D scene (label render).

#include "kinframe/scene/scene.h"
#include "snapshot.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace kinframe;

namespace {
const std::string kTemp = KINFRAME_TEST_TEMP;
const std::string kBaselines = KINFRAME_BASELINES_DIR;
constexpr int kW = 640;
constexpr int kH = 480;
} // namespace

TEST(RenderSnapshot, DemoSceneMatchesBaseline) {
    std::filesystem::create_directories(kTemp);
    const std::string out = kTemp + "/demo_scene.render.png";
    const auto status =
        scene::renderToPng(scene::makeDemoScene(), scene::CameraPreset::Oblique, kW, kH, out);
    ASSERT_TRUE(status.ok()) << status.error().str();
    const auto outcome = snapshot::checkSnapshot("demo_scene", out, kBaselines, kTemp);
    std::cout << outcome.message << '\n';
    EXPECT_TRUE(outcome.passed) << outcome.message;
}

TEST(RenderSnapshot, HarnessReportsADifferentScene) {
    // The harness must be able to fail: a scene with the figure moved and without the floor
    // must not pass against the demo baseline.
    std::filesystem::create_directories(kTemp);
    scene::SceneContent different = scene::makeDemoScene();
    different.showFloor = false;
    for (auto& p : different.skeletons.front().points) {
        p += Vec3(0.0, 0.6, 0.0);
    }
    const std::string out = kTemp + "/different_scene.render.png";
    ASSERT_TRUE(scene::renderToPng(different, scene::CameraPreset::Oblique, kW, kH, out).ok());
    const std::string baseline = kBaselines + "/demo_scene.png";
    ASSERT_TRUE(std::filesystem::exists(baseline)) << "baseline missing: " << baseline;
    const auto c = snapshot::compareFiles(out, baseline);
    EXPECT_TRUE(c.sameSize);
    EXPECT_LT(c.ssim, snapshot::kSsimThreshold) << "the harness did not see the difference";
    const auto outcome =
        snapshot::checkSnapshot("demo_scene", out, kBaselines, kTemp + "/harness_self_check");
    EXPECT_FALSE(outcome.passed);
    EXPECT_TRUE(std::filesystem::exists(kTemp + "/harness_self_check/demo_scene.diff.png"));
}

TEST(RenderSnapshot, IdenticalRendersScoreOne) {
    const std::string a = kTemp + "/twice_a.png";
    const std::string b = kTemp + "/twice_b.png";
    ASSERT_TRUE(
        scene::renderToPng(scene::makeDemoScene(), scene::CameraPreset::Front, 320, 240, a).ok());
    ASSERT_TRUE(
        scene::renderToPng(scene::makeDemoScene(), scene::CameraPreset::Front, 320, 240, b).ok());
    const auto c = snapshot::compareFiles(a, b);
    EXPECT_GT(c.ssim, 0.999);
}

TEST(RenderSnapshot, RefusesAbsurdSizes) {
    const auto status = scene::renderToPng(scene::makeDemoScene(), scene::CameraPreset::Front, 4, 4,
                                           kTemp + "/x.png");
    ASSERT_FALSE(status.ok());
    EXPECT_NE(status.error().str().find("image size"), std::string::npos);
}
