// The KERAAL pair of ../shared/real_samples end to end: import, processing, the body check and
// the sensor's own orientations (README "A real recording").

#include "kinframe/io/keraal_import.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/util/files.h"

#include "../unit/real_samples.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace kinframe;
namespace fs = std::filesystem;

namespace {

const char* kKinect = "G3-Kinect-ELK-P1T1-Unknown-C-0.txt";
const char* kVicon = "G3-Vicon-ELK-P1T1-Unknown-C-0.txt";

std::string tempDir(const std::string& name) {
    const std::string d = std::string(KINFRAME_TEST_TEMP) + "/real/" + name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A folder with the KERAAL pair, the Vicon file's targets a and b exchanged on every line
// (a == b: unchanged).
std::string makePairFolder(const std::string& name, size_t a, size_t b) {
    const std::string dir = tempDir(name);
    const std::string src = test::sample("keraal");
    fs::copy_file(src + "/" + kKinect, dir + "/" + kKinect);
    const auto text = util::readWholeFile(src + "/" + kVicon);
    EXPECT_TRUE(text);
    std::ofstream out(dir + "/" + kVicon);
    std::istringstream in(*text);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::vector<std::string> f;
        for (std::string x; ls >> x;) {
            f.push_back(x);
        }
        if (f.size() == 119) {
            for (size_t i = 0; i < 7; ++i) {
                std::swap(f[7 * a + i], f[7 * b + i]);
            }
        }
        for (size_t i = 0; i < f.size(); ++i) {
            out << (i ? " " : "") << f[i];
        }
        out << '\n';
    }
    return dir;
}

struct Processed {
    std::shared_ptr<pipeline::SessionData> data;
    std::unique_ptr<pipeline::Analysis> analysis;
    [[nodiscard]] const pipeline::StatRow* find(const std::string& joint, const std::string& method,
                                                int axis) const {
        for (const auto& r : analysis->getTables().stats) {
            if (data->model.joints[static_cast<size_t>(r.joint)].name == joint &&
                r.method == method && r.axis == axis) {
                return &r;
            }
        }
        return nullptr;
    }
    [[nodiscard]] std::vector<std::string> warnings() const {
        return data->trials.at(0).quality.warnings;
    }
};

Processed processFolder(const std::string& folder) {
    auto s = io::makeKeraalSession(folder, folder + "/session");
    EXPECT_TRUE(s) << (s ? "" : s.error().str());
    Processed p;
    if (!s) {
        return p;
    }
    auto d = pipeline::prepareSession(*s, io::Edits{}, pipeline::ProcessingOptions{});
    EXPECT_TRUE(d) << (d ? "" : d.error().str());
    if (!d) {
        return p;
    }
    p.data = std::make_shared<pipeline::SessionData>(std::move(*d));
    p.analysis = std::make_unique<pipeline::Analysis>(p.data);
    p.analysis->recompute(pipeline::makeAnalysisSettings(p.data->model, io::Edits{}));
    return p;
}

bool mentions(const std::vector<std::string>& warnings, const std::string& what) {
    for (const auto& w : warnings) {
        if (w.find(what) != std::string::npos) {
            return true;
        }
    }
    return false;
}

} // namespace

TEST(RealRecording, KeraalImportPairsFilesIntoASession) {
    REQUIRE_SAMPLE(test::sample("keraal"));
    const std::string dir = makePairFolder("import", 0, 0);
    std::ofstream(dir + "/G3-Kinect-RTK-P2T3-Unknown-C-0.txt") << "\n"; // no Vicon partner
    std::vector<std::string> notes;
    auto s = io::makeKeraalSession(dir, dir + "/session", &notes);
    ASSERT_TRUE(s) << s.error().str();
    ASSERT_EQ(s->subjects.size(), 1u);
    EXPECT_EQ(s->subjects[0].id, "P1");
    EXPECT_TRUE(s->subjects[0].staticMb.empty());
    ASSERT_EQ(s->subjects[0].trials.size(), 1u);
    EXPECT_EQ(s->subjects[0].trials[0].movement, "ELK");
    EXPECT_EQ(s->subjects[0].trials[0].repetition, 1);
    ASSERT_EQ(s->movements.size(), 1u);
    EXPECT_EQ(s->movements[0].joints,
              (std::vector<std::string>{"R_elbow", "L_elbow", "R_shoulder", "L_shoulder"}));
    EXPECT_EQ(s->ratesHz.at("mb"), 60.0);
    EXPECT_EQ(s->ratesHz.at("kinect"), 30.0);
    EXPECT_EQ(s->bodies.at("L_forearm"), "left_forearm");
    EXPECT_EQ(s->referenceAnchor, "rest");
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_NE(notes[0].find("P2T3"), std::string::npos);
    // Written and read back: the session's own movements and keys survive.
    fs::create_directories(s->folder);
    ASSERT_TRUE(io::saveSession(*s));
    auto back = io::loadSession(s->folder);
    ASSERT_TRUE(back) << back.error().str();
    EXPECT_EQ(back->movements.size(), 1u);
    EXPECT_EQ(back->movements[0].joints.size(), 4u);
    EXPECT_EQ(back->bodies, s->bodies);
    EXPECT_TRUE(back->streamsStartedTogether);
}

// The shared file itself: its left arm and left forearm targets are where the other's label
// says (README "A real recording"); the detector reports both, and the swap.
TEST(RealRecording, ElkAsShippedFlagsTheSwappedLeftTargets) {
    REQUIRE_SAMPLE(test::sample("keraal"));
    const Processed p = processFolder(makePairFolder("shipped", 0, 0));
    ASSERT_TRUE(p.analysis);
    const auto w = p.warnings();
    EXPECT_TRUE(mentions(w, "body left_arm does not ride on L_arm"));
    EXPECT_TRUE(mentions(w, "body left_forearm does not ride on L_forearm"));
    EXPECT_TRUE(mentions(w, "bodies left_arm and left_forearm look swapped"));
    EXPECT_FALSE(mentions(w, "does not ride on R_"));
    // The fix first, as its own warning (not at the end of the evidence).
    ASSERT_FALSE(w.empty());
    EXPECT_EQ(w.front().rfind("bodies left_arm and left_forearm look swapped", 0), 0u) << w.front();
    // The fix, read back from the warning as the bodies editor does; other text proposes none.
    const auto swap = pipeline::parseBodySwapWarning(w.front());
    ASSERT_TRUE(swap.has_value()) << w.front();
    EXPECT_EQ(*swap, (pipeline::BodySwap{"L_arm", "left_arm", "L_forearm", "left_forearm"}));
    EXPECT_EQ(pipeline::formatBodySwapWarning(*swap), w.front());
    EXPECT_FALSE(pipeline::parseBodySwapWarning(w.front() + " now"));
    EXPECT_FALSE(pipeline::parseBodySwapWarning(w.back()));
    // The two segments are listed as unavailable, with why (quality.csv unavailable_segments).
    const auto& t = p.data->trials.at(0);
    for (const char* seg : {"L_arm", "L_forearm"}) {
        const auto s = p.data->model.findSegment(seg);
        ASSERT_TRUE(s.has_value());
        EXPECT_NE(t.unavailable.at(static_cast<size_t>(*s)).find("does not ride on it"),
                  std::string::npos)
            << seg;
    }
    EXPECT_EQ(t.unavailable.at(static_cast<size_t>(*p.data->model.findSegment("R_arm"))), "");
    // Never silently used: the left elbow and shoulder are n/a, the right ones are not.
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(p.find("L_elbow", "TP", a)->r.n, 0);
        EXPECT_EQ(p.find("L_shoulder", "EB", a)->r.n, 0);
        EXPECT_EQ(p.find("R_elbow", "TP", a)->r.n, 1);
    }
}

TEST(RealRecording, ElkWithTheLeftTargetsExchangedBackRunsEndToEnd) {
    REQUIRE_SAMPLE(test::sample("keraal"));
    const Processed p = processFolder(makePairFolder("fixed", 1, 3));
    ASSERT_TRUE(p.analysis);
    EXPECT_FALSE(mentions(p.warnings(), "does not ride")) << p.warnings().size();
    const pipeline::PreparedTrial& t = p.data->trials.at(0);
    EXPECT_EQ(t.reference, "anchored to Kinect");
    EXPECT_TRUE(t.lagRefined);
    EXPECT_LT(std::abs(t.kinectLagS), 0.2);      // started together: the clocks agree closely
    EXPECT_EQ(t.kinectNorm.size(), 101u * 100u); // positions and orientations
    for (const char* joint : {"R_elbow", "L_elbow", "R_shoulder", "L_shoulder"}) {
        for (const auto& method : pipeline::kMethodRows) {
            for (int a = 0; a < 3; ++a) {
                const pipeline::StatRow* r = p.find(joint, method, a);
                if (method == "LM") { // no learned model: no row
                    EXPECT_EQ(r, nullptr) << joint;
                    continue;
                }
                ASSERT_NE(r, nullptr) << joint << " " << method;
                if (method == "IK") {
                    EXPECT_EQ(r->r.n, 0) << "no angles file: the IK row is empty";
                    continue;
                }
                EXPECT_TRUE(std::isfinite(r->r.mean)) << joint << " " << method << " " << a;
                EXPECT_TRUE(std::isfinite(r->geo.mean)) << joint << " " << method;
                EXPECT_GE(r->geo.mean, 0.0);
                EXPECT_LE(r->geo.mean, 180.0);
            }
        }
    }
    // Curves for every analysed joint, and a ranking of the arm segments with KS in it.
    size_t curves = 0;
    for (const auto& c : p.analysis->getTables().curves) {
        curves += c.system == "kinect" ? 1 : 0;
    }
    // IK: no angles file; LM: no learned model.
    EXPECT_EQ(curves, 4u * 3u * (pipeline::kMethodRows.size() - 2));
    bool ksRanked = false;
    for (const auto& r : p.analysis->getTables().ranking) {
        ksRanked = ksRanked || (r.segment == "L_forearm" && r.method == "KS");
    }
    EXPECT_TRUE(ksRanked);
}

TEST(RealRecording, DetectorFindsTwoRightTargetsExchanged) {
    REQUIRE_SAMPLE(test::sample("keraal"));
    // Targets 0 (right forearm) and 2 (right arm) exchanged, on top of the shipped left swap.
    const Processed p = processFolder(makePairFolder("right_swapped", 0, 2));
    ASSERT_TRUE(p.analysis);
    const auto w = p.warnings();

    EXPECT_TRUE(mentions(w, "does not ride on R_arm"));
    EXPECT_TRUE(mentions(w, "does not ride on R_forearm"));
    EXPECT_TRUE(mentions(w, "bodies right_arm and right_forearm look swapped: map R_arm to "
                            "right_forearm and R_forearm to right_arm"));
    EXPECT_FALSE(mentions(w, "does not ride on R_thigh"));
    EXPECT_EQ(p.find("R_elbow", "TP", 0)->r.n, 0);
}
