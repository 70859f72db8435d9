// The marker-map matcher on the label sets of the real recordings in ../shared/real_samples,
// several schools of naming, against hand-written tables (tests/fixtures/marker_maps): what
// each label set should map, every other model marker staying unmatched. Also the spellings
// of one marker labs use, and the movement-name matcher of `init`.

#include "kinframe/io/recording.h"
#include "kinframe/io/session_init.h"
#include "kinframe/model/marker_match.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace kinframe;

namespace {

const MarkerSynonyms& synonyms() {
    static const MarkerSynonyms s = loadMarkerSynonyms(getDefaultMarkerSynonymsPath()).value();
    return s;
}

const BodyModel& model() {
    static const BodyModel m = loadBodyModel(getDefaultModelsDir(), "thesis").value();
    return m;
}

std::map<std::string, std::string> readTable(const std::string& name) {
    std::ifstream f(std::string(KINFRAME_FIXTURES_DIR) + "/marker_maps/" + name + ".txt");
    EXPECT_TRUE(f) << name;
    std::map<std::string, std::string> out;
    for (std::string line; std::getline(f, line);) {
        if (line.empty() || line[0] == '#') {
            continue;
        }
        std::istringstream ss(line);
        std::string marker, label;
        ss >> marker >> label;
        EXPECT_FALSE(label.empty()) << name << ": " << line;
        EXPECT_EQ(out.count(marker), 0U) << name << ": " << marker << " twice";
        out[marker] = label;
    }
    return out;
}

void expectTable(const std::string& recording, const std::string& table) {
    auto rec = io::readRecording(std::string(KINFRAME_REAL_SAMPLES_DIR) + "/" + recording);
    ASSERT_TRUE(rec) << rec.error().str();
    const auto want = readTable(table);
    const MarkerMapProposal p = proposeMarkerMap(model(), rec->labels, synonyms());
    EXPECT_EQ(p.matched, want) << recording;
    // Every model marker is either matched or listed unmatched, and no label is used twice.
    EXPECT_EQ(p.matched.size() + p.unmatchedMarkers.size(),
              static_cast<size_t>(model().measuredCount));
    std::set<std::string> labels;
    for (const auto& [m, l] : p.matched) {
        EXPECT_TRUE(labels.insert(l).second) << l << " mapped twice";
    }
    EXPECT_EQ(p.matched.size() + p.unusedLabels.size() + p.duplicates.size(), rec->labelCount());
}

} // namespace

TEST(MarkerMatch, Eb015ClustersKeepTheirNames) {
    expectTable("c3d/btk_Eb015pi.c3d", "btk_Eb015pi");
}

TEST(MarkerMatch, QualisysCastSet) {
    expectTable("c3d/ezc3d_Qualisys.c3d", "ezc3d_Qualisys");
}

TEST(MarkerMatch, BtkGaitDottedNames) {
    expectTable("trc/btk_Gait.trc", "btk_Gait");
}

TEST(MarkerMatch, OpenSimGait2354) {
    expectTable("trc/opensim_Gait2354_subject01_walk1.trc", "opensim_Gait2354");
}

TEST(MarkerMatch, QtmUnnamedMarkersMatchNothing) {
    expectTable("qtm_tsv/reiv27_Measurement1.tsv", "reiv27_Measurement1");
}

TEST(MarkerMatch, OneMarkerAsLabsSpellIt) {
    for (const char* l : {"RASI", "R_ASIS", "R.ASIS", "RightASIS", "Right_ASIS", "rasis",
                          "Subject:RASI", "Jane Doe:R_IAS", "ASIS_R", "R ASIS", "r.asi"}) {
        EXPECT_EQ(matchMarkerLabel(l, synonyms()), "RASI") << l;
    }
    for (const char* l : {"LKNEM", "L_FME", "L.Knee.Medial", "LeftKneeMedial", "Subject:LKNEM"}) {
        EXPECT_EQ(matchMarkerLabel(l, synonyms()), "LKNEM") << l;
    }
    EXPECT_EQ(matchMarkerLabel("R_THIGH_1", synonyms()), "RTH1");
    EXPECT_EQ(matchMarkerLabel("LForearm4", synonyms()), "LFA4");
    EXPECT_EQ(matchMarkerLabel("CV7", synonyms()), "C7");
    // Not markers of the model: no guess.
    for (const char* l : {"R.Wrist", "RTH5", "R.Thigh", "ASIS", "New 0003", "V.Sacral", "RFT1", "",
                          ":", "Subject:"}) {
        EXPECT_EQ(matchMarkerLabel(l, synonyms()), "") << l;
    }
}

TEST(MarkerMatch, ExactNamesWinOverSynonyms) {
    // "RKNE" (Plug-in Gait's lateral knee) names RKNEL, but the lab's own RKNEL takes it.
    const auto p =
        proposeMarkerMap(model(), {"RKNE", "RKNEL", "Subject:RASI", "R_ASIS"}, synonyms());
    EXPECT_EQ(p.matched.at("RKNEL"), "RKNEL");
    EXPECT_EQ(p.matched.at("RASI"), "Subject:RASI");
    EXPECT_EQ(p.duplicates, (std::vector<std::string>{"RKNE (also RKNEL)", "R_ASIS (also RASI)"}));
    // The map leaves a subject prefix out; other names are stored.
    EXPECT_TRUE(p.getMarkerMap().empty());
    const auto q = proposeMarkerMap(model(), {"Jane:R_IAS", "LASI"}, synonyms());
    EXPECT_EQ(q.getMarkerMap(), (std::map<std::string, std::string>{{"RASI", "R_IAS"}}));
}

TEST(MarkerMatch, SegmentsWithoutTheirMarkersAreUnavailable) {
    auto rec =
        io::readRecording(std::string(KINFRAME_REAL_SAMPLES_DIR) + "/c3d/ezc3d_Qualisys.c3d");
    ASSERT_TRUE(rec);
    const auto p = proposeMarkerMap(model(), rec->labels, synonyms());
    std::vector<bool> present(static_cast<size_t>(model().measuredCount));
    for (size_t i = 0; i < present.size(); ++i) {
        present[i] = p.matched.count(model().mbLabels[i]) != 0;
    }
    const auto un = findUnavailableSegments(model(), present);
    // The trunk and head are all anatomical markers; every limb needs its cluster.
    EXPECT_EQ(un.count("head") + un.count("chest") + un.count("abdomen"), 0U);
    for (const char* s :
         {"R_arm", "R_forearm", "R_thigh", "R_leg", "L_arm", "L_forearm", "L_thigh", "L_leg"}) {
        ASSERT_EQ(un.count(s), 1U) << s;
    }
    EXPECT_EQ(un.at("R_thigh"), "no RTH1, RTH2, RTH3, RTH4");
    // Without one pelvis marker the hip centres go, and with them the abdomen, both thighs and
    // both legs (the leg's third point is the hip centre).
    present.assign(present.size(), true);
    present[static_cast<size_t>(*model().findMbIndex("RPSI"))] = false;
    const auto noPsis = findUnavailableSegments(model(), present);
    EXPECT_EQ(noPsis.size(), 5U);
    EXPECT_EQ(noPsis.at("abdomen"), "no RPSI");
    EXPECT_EQ(noPsis.count("R_thigh") + noPsis.count("L_thigh"), 2U);
    EXPECT_EQ(noPsis.count("R_leg") + noPsis.count("L_leg"), 2U);
}

TEST(MovementNames, AbbreviationsAndStatic) {
    const auto m = loadMovements(getDefaultMovementsPath()).value();
    for (const char* n :
         {"knee_flexion", "KneeFlex", "knee flexion", "kflex", "Knee-Flexion", "KNEEFLEXION"}) {
        EXPECT_EQ(io::matchMovementName(n, m), "knee_flexion") << n;
    }
    EXPECT_EQ(io::matchMovementName("ShoulderAbd", m), "shoulder_abduction");
    EXPECT_EQ(io::matchMovementName("hrot", m), "hip_rotation");
    for (const char* n : {"static", "Standing", "calib", "STATIC_TRIAL"}) {
        EXPECT_EQ(io::matchMovementName(n, m), "static") << n;
    }
    std::vector<std::string> cand;
    EXPECT_EQ(io::matchMovementName("sh", m, &cand), "");
    EXPECT_EQ(io::matchMovementName("flexion", m), "");
    EXPECT_EQ(io::matchMovementName("jumping_jacks", m), "");
    EXPECT_EQ(io::matchMovementName("hflex", m), "hip_flexion");
    EXPECT_EQ(io::matchMovementName("sflex", m), "shoulder_flexion");
    EXPECT_EQ(io::matchMovementName("s", m, &cand), "");
}
