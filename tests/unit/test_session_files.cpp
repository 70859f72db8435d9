// session.json and kinframe.json: round trips, unknown keys kept, clear errors (FORMATS.md).

#include "kinframe/io/session.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/util/files.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace kinframe;

namespace {
std::string tempDir(const std::string& name) {
    const std::string d = std::string(KINFRAME_TEST_TEMP) + "/session_files/" + name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}
} // namespace

TEST(Edits, RoundTripKeepsEverythingAndUnknownKeys) {
    const std::string dir = tempDir("roundtrip");
    const std::string path = dir + "/kinframe.json";
    ASSERT_TRUE(util::writeFileAtomically(path, R"({"format": "kinframe-edits", "version": 1,
        "events": {"S01/knee_flexion/1": {"mb": [1.5, 4.25], "kinect1": [10.0, 12.5], "source": "auto"}},
        "methods": {"thigh": {"method": "EB", "align": "static", "branch": "thesis"}},
        "kinect_choice": {"S01/knee_flexion/1": "kinect2"},
        "excluded": {"subjects": ["S07"], "trials": ["S01/knee_flexion/2"]},
        "settings": {"filter": "butterworth", "band": "between", "euler": "XZY"},
        "lab_notes": {"operator": "A. B.", "room": 3}})")
                    .ok());
    auto e = io::loadEdits(path);
    ASSERT_TRUE(e.ok()) << e.error().str();
    EXPECT_EQ(e->events.at("S01/knee_flexion/1").mb->endS, 4.25);
    EXPECT_FALSE(e->events.at("S01/knee_flexion/1").kinect2.has_value());
    EXPECT_EQ(e->events.at("S01/knee_flexion/1").source, "auto");
    EXPECT_EQ(e->getSegmentSettings("R_thigh").method, Method::EB); // side-less name for both sides
    EXPECT_EQ(e->getSegmentSettings("L_thigh").align, AlignMode::Static);
    EXPECT_EQ(e->getSegmentSettings("R_leg").method, Method::TP); // the default
    EXPECT_EQ(e->kinectChoice.at("S01/knee_flexion/1"), "kinect2");
    EXPECT_EQ(e->excludedSubjects, std::vector<std::string>{"S07"});
    EXPECT_EQ(e->settings.band, BandMode::Between);
    EXPECT_EQ(e->settings.euler, "XZY");
    ASSERT_TRUE(io::saveEdits(*e, path).ok());
    auto again = io::loadEdits(path);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*again, *e);
    EXPECT_NE(util::readWholeFile(path)->find("\"lab_notes\""), std::string::npos);
    EXPECT_NE(util::readWholeFile(path)->find("A. B."), std::string::npos);
}

TEST(Edits, MissingFileIsTheDefaultsAndBadValuesAreNamed) {
    const std::string dir = tempDir("bad");
    auto none = io::loadEdits(dir + "/kinframe.json");
    ASSERT_TRUE(none.ok());
    EXPECT_TRUE(none->events.empty());
    ASSERT_TRUE(
        util::writeFileAtomically(
            dir + "/kinframe.json",
            R"({"format": "kinframe-edits", "version": 1, "methods": {"R_arm": {"method": "XX"}}})")
            .ok());
    auto bad = io::loadEdits(dir + "/kinframe.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().str().find("methods.R_arm.method"), std::string::npos)
        << bad.error().str();
    ASSERT_TRUE(
        util::writeFileAtomically(
            dir + "/kinframe.json",
            R"({"format": "kinframe-edits", "version": 1, "events": {"k": {"mb": [3, 2]}}})")
            .ok());
    auto reversed = io::loadEdits(dir + "/kinframe.json");
    ASSERT_FALSE(reversed.ok());
    EXPECT_NE(reversed.error().str().find("after the start"), std::string::npos)
        << reversed.error().str();
}

// The wavelet, its levels and the cluster fit are settings of kinframe.json (a run the command
// line made with --kinect-level 6 is reproduced in the window by the setting): read, checked,
// written back, and applied by makeProcessingOptions.
TEST(Edits, FilterSettingsAreReadCheckedWrittenBackAndApplied) {
    const std::string dir = tempDir("filter_settings");
    const std::string path = dir + "/kinframe.json";
    auto write = [&](const std::string& settings) {
        EXPECT_TRUE(util::writeFileAtomically(path, R"({"format": "kinframe-edits", "version": 1,
                                               "settings": {)" +
                                                        settings + "}}")
                        .ok());
        return io::loadEdits(path);
    };
    auto e = write(R"("wavelet": "db6", "mb_level": 2, "kinect_level": 6, "cluster_fit": "svd")");
    ASSERT_TRUE(e.ok()) << e.error().str();
    EXPECT_EQ(e->settings.wavelet, "db6");
    EXPECT_EQ(e->settings.mbLevel, 2);
    EXPECT_EQ(e->settings.kinectLevel, 6);
    EXPECT_EQ(e->settings.clusterFit, "svd");
    const pipeline::ProcessingOptions o = pipeline::makeProcessingOptions(*e);
    EXPECT_EQ(o.mbWavelet.wavelet, "db6");
    EXPECT_EQ(o.mbWavelet.level, 2);
    EXPECT_EQ(o.kinectWavelet.level, 6);
    EXPECT_EQ(o.clusterFit, ClusterFit::Svd);
    ASSERT_TRUE(io::saveEdits(*e, path).ok());
    auto again = io::loadEdits(path);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->settings, e->settings);
    // The defaults: db4, levels 3 and 5, basis3 (what process used before it read them).
    auto none = write("");
    ASSERT_TRUE(none.ok());
    const pipeline::ProcessingOptions d = pipeline::makeProcessingOptions(*none);
    EXPECT_EQ(d.mbWavelet.wavelet, "db4");
    EXPECT_EQ(d.mbWavelet.level, 3);
    EXPECT_EQ(d.kinectWavelet.level, 5);
    EXPECT_EQ(d.clusterFit, ClusterFit::Basis3);
    for (const auto& [bad, key] :
         {std::pair{R"("wavelet": "sym4")", "settings.wavelet"},
          std::pair{R"("wavelet": "db11")", "settings.wavelet"},
          std::pair{R"("wavelet": "db99999999999999999999")", "settings.wavelet"},
          std::pair{R"("mb_level": 0)", "settings.mb_level"},
          std::pair{R"("kinect_level": "6")", "settings.kinect_level"},
          std::pair{R"("cluster_fit": "icp")", "settings.cluster_fit"}}) {
        auto r = write(bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().str().find(key), std::string::npos) << r.error().str();
    }
}

TEST(Edits, ANewerVersionIsReadButNeverOverwritten) {
    const std::string dir = tempDir("newer");
    const std::string path = dir + "/kinframe.json";
    const std::string text = R"({"format": "kinframe-edits", "version": 2, "future": true})";
    ASSERT_TRUE(util::writeFileAtomically(path, text).ok());
    auto e = io::loadEdits(path);
    ASSERT_TRUE(e.ok());
    EXPECT_FALSE(e->readOnlyReason.empty());
    EXPECT_FALSE(io::saveEdits(*e, path).ok());
    EXPECT_EQ(*util::readWholeFile(path), text);
}

TEST(Session, ManifestErrorsNameTheEntry) {
    const std::string dir = tempDir("manifest");
    ASSERT_TRUE(util::writeFileAtomically(dir + "/session.json",
                                          R"({"format": "kinframe-session", "version": 1,
        "subjects": [{"id": "S01", "trials": [{"movement": "elbow_flexion", "repetition": 1,
        "mb": "S01/e/1/mb.tsv", "kinect": ["S01/e/1/k.csv"]}]}]})")
                    .ok());
    auto s = io::loadSession(dir);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().str().find("S01/elbow_flexion/1 mb"), std::string::npos) << s.error().str();
    EXPECT_NE(s.error().str().find("S01/e/1/mb.tsv"), std::string::npos);
    EXPECT_FALSE(io::loadSession(dir + "/nowhere").ok());
}

TEST(Edits, UnknownKeysSurviveAtEveryDepth) {
    // What a newer KinFrame might add inside known entries: an event's note, a method's
    // parameter, a settings field, an exclusion reason.
    const std::string dir = tempDir("deep");
    const std::string path = dir + "/kinframe.json";
    ASSERT_TRUE(util::writeFileAtomically(path, R"({"format": "kinframe-edits", "version": 1,
        "events": {"S01/knee_flexion/1": {"mb": [1.5, 4.25], "source": "manual",
                                          "note": {"by": "A. B.", "confidence": 0.9}},
                   "S01/knee_flexion/2": {"mb": [1.0, 2.0], "note": "drop me with my event"}},
        "methods": {"thigh": {"method": "EB", "align": "static", "branch": "thesis",
                              "window_ms": 40}},
        "excluded": {"subjects": [], "trials": [], "reasons": {"S07": "fell"}},
        "settings": {"filter": "wavelet", "band": "thesis", "euler": "ZYX", "future": [1, 2]}})")
                    .ok());
    auto e = io::loadEdits(path);
    ASSERT_TRUE(e.ok()) << e.error().str();
    // Edit each known entry that carries unknown keys, and remove one event.
    e->events.at("S01/knee_flexion/1").mb = EventPair{2.0, 5.0};
    e->events.erase("S01/knee_flexion/2");
    e->methods.at("thigh").method = Method::SP;
    e->excludedSubjects = {"S07"};
    e->settings.euler = "XZY";
    ASSERT_TRUE(io::saveEdits(*e, path).ok());
    const auto j = nlohmann::json::parse(*util::readWholeFile(path));
    EXPECT_EQ(j["events"]["S01/knee_flexion/1"]["note"]["by"], "A. B.");
    EXPECT_EQ(j["events"]["S01/knee_flexion/1"]["mb"][0], 2.0);
    EXPECT_FALSE(j["events"].contains("S01/knee_flexion/2"));
    EXPECT_EQ(j["methods"]["thigh"]["window_ms"], 40);
    EXPECT_EQ(j["methods"]["thigh"]["method"], "SP");
    EXPECT_EQ(j["excluded"]["reasons"]["S07"], "fell");
    EXPECT_EQ(j["excluded"]["subjects"][0], "S07");
    EXPECT_EQ(j["settings"]["future"][1], 2);
    EXPECT_EQ(j["settings"]["euler"], "XZY");
}

TEST(Session, UnknownKeysSurviveAtEveryDepthOfTheManifest) {
    const std::string dir = tempDir("deep_session");
    for (const char* f : {"mb.tsv", "k1.csv", "smb.tsv", "sk1.csv"}) {
        ASSERT_TRUE(util::writeFileAtomically(dir + "/" + f, "x").ok());
    }
    ASSERT_TRUE(util::writeFileAtomically(dir + "/session.json", R"({
        "format": "kinframe-session", "version": 1, "name": "deep", "model": "thesis",
        "lab": {"site": "Lyon"},
        "subjects": [{"id": "S01", "height_m": 1.72,
                      "static": {"mb": "smb.tsv", "kinect": ["sk1.csv"], "pose": "T"},
                      "trials": [{"movement": "knee_flexion", "repetition": 1, "mb": "mb.tsv",
                                  "kinect": ["k1.csv"], "operator": "A. B."}]}]})")
                    .ok());
    auto s = io::loadSession(dir);
    ASSERT_TRUE(s.ok()) << s.error().str();
    s->name = "renamed";
    ASSERT_TRUE(io::saveSession(*s).ok());
    const auto j = nlohmann::json::parse(*util::readWholeFile(dir + "/session.json"));
    EXPECT_EQ(j["name"], "renamed");
    EXPECT_EQ(j["lab"]["site"], "Lyon");
    EXPECT_EQ(j["subjects"][0]["height_m"], 1.72);
    EXPECT_EQ(j["subjects"][0]["static"]["pose"], "T");
    EXPECT_EQ(j["subjects"][0]["static"]["mb"], "smb.tsv");
    EXPECT_EQ(j["subjects"][0]["trials"][0]["operator"], "A. B.");
    EXPECT_EQ(j["subjects"][0]["trials"][0]["kinect"][0], "k1.csv");
    auto again = io::loadSession(dir);
    ASSERT_TRUE(again.ok()) << again.error().str();
    EXPECT_EQ(again->subjects[0].trials[0].mb, s->subjects[0].trials[0].mb);
}

TEST(SessionFiles, RatesHzAreReadCheckedAndWrittenBack) {
    const std::string dir = std::string(KINFRAME_TEST_TEMP) + "/rates_hz";
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/a.tsv") << "";
    std::ofstream(dir + "/k.txt") << ""; // the manifest only checks that files exist
    auto write = [&](const std::string& extra) {
        std::ofstream(dir + "/session.json")
            << R"({"format": "kinframe-session", "version": 1, )" << extra
            << R"("subjects": [{"id": "S01", "trials": [{"movement": "knee_flexion", )"
            << R"("repetition": 1, "mb": "a.tsv", "kinect": ["k.txt"]}]}]})";
    };
    write(R"("rates_hz": {"mb": 60, "kinect": 30}, "streams_started_together": true, )");
    auto s = io::loadSession(dir);
    ASSERT_TRUE(s.ok()) << (s.ok() ? "" : s.error().str());
    EXPECT_EQ(s->ratesHz.at("mb"), 60.0);
    EXPECT_EQ(s->ratesHz.at("kinect"), 30.0);
    EXPECT_TRUE(s->streamsStartedTogether);
    ASSERT_TRUE(io::saveSession(*s).ok());
    auto again = io::loadSession(dir);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->ratesHz, s->ratesHz);
    EXPECT_TRUE(again->streamsStartedTogether);
    write(R"("rates_hz": {"kinect": -3}, )");
    auto bad = io::loadSession(dir);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().str().find("rates_hz"), std::string::npos) << bad.error().str();
    // A segmented session anchors at each repetition's start unless it says otherwise.
    write(R"("segmented": true, )");
    auto seg = io::loadSession(dir);
    ASSERT_TRUE(seg.ok()) << seg.error().str();
    EXPECT_TRUE(seg->segmented);
    EXPECT_EQ(seg->referenceAnchor, "repetition_start");
    ASSERT_TRUE(io::saveSession(*seg).ok());
    auto segAgain = io::loadSession(dir);
    ASSERT_TRUE(segAgain.ok());
    EXPECT_TRUE(segAgain->segmented);
    EXPECT_EQ(segAgain->referenceAnchor, "repetition_start");
    write(R"("segmented": true, "reference_anchor": "rest", )");
    EXPECT_EQ(io::loadSession(dir)->referenceAnchor, "rest");
    for (const char* wrong : {R"("segmented": "yes", )", R"("reference_anchor": "first", )",
                              R"("reference_anchor": 3, )"}) {
        write(wrong);
        auto r = io::loadSession(dir);
        ASSERT_FALSE(r.ok()) << wrong;
        EXPECT_NE(r.error().str().find(std::string(wrong).substr(1, 9)), std::string::npos)
            << r.error().str();
    }
    // Paths are shown as the folder names them, without "…/../".
    std::filesystem::create_directories(dir + "/sub");
    std::ofstream(dir + "/session.json")
        << R"({"format": "kinframe-session", "version": 1, "subjects": [{"id": "S01", )"
        << R"("trials": [{"movement": "knee_flexion", "repetition": 1, )"
        << R"("mb": "sub/../a.tsv", "kinect": ["k.txt"]}]}]})";
    auto norm = io::loadSession(dir);
    ASSERT_TRUE(norm.ok()) << norm.error().str();
    EXPECT_EQ(norm->subjects[0].trials[0].mb,
              (std::filesystem::path(norm->folder) / "a.tsv").string());
}

TEST(AtomicFile, AWriterInPiecesReplacesTheTargetOnlyOnCommit) {
    namespace fs = std::filesystem;
    const std::string dir = tempDir("pieces");
    const std::string path = dir + "/curves.csv";
    ASSERT_TRUE(util::writeFileAtomically(path, "old\n").ok());
    auto files = [&] {
        size_t n = 0;
        for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) {
            ++n;
        }
        return n;
    };
    {
        // Abandoned half way (an export that fails later): the old file stays, no temporary.
        auto w = util::AtomicFileWriter::open(path);
        ASSERT_TRUE(w.ok()) << w.error().str();
        ASSERT_TRUE(w->append("new, ").ok());
        EXPECT_EQ(files(), 2u); // the target and the temporary file beside it
        EXPECT_EQ(*util::readWholeFile(path), "old\n");
    }
    EXPECT_EQ(files(), 1u);
    EXPECT_EQ(*util::readWholeFile(path), "old\n");
    auto w = util::AtomicFileWriter::open(path);
    ASSERT_TRUE(w.ok());
    std::string expected;
    for (int i = 0; i < 1000; ++i) {
        const std::string piece = "piece " + std::to_string(i) + "\n";
        ASSERT_TRUE(w->append(piece).ok());
        expected += piece;
    }
    EXPECT_EQ(*util::readWholeFile(path), "old\n");
    ASSERT_TRUE(w->commit().ok());
    EXPECT_EQ(*util::readWholeFile(path), expected);
    EXPECT_EQ(files(), 1u);
    EXPECT_FALSE(w->append("more").ok()); // committed: nothing more goes in
    EXPECT_FALSE(w->commit().ok());
    EXPECT_EQ(*util::readWholeFile(path), expected);
    // A folder that does not exist: an error naming the file.
    auto none = util::AtomicFileWriter::open(dir + "/missing/x.csv");
    ASSERT_FALSE(none.ok());
    EXPECT_NE(none.error().str().find("x.csv"), std::string::npos) << none.error().str();
}

// The cache's reader: one buffer for many files, so each file must replace what the last left.
TEST(AtomicFile, ReadingIntoABufferReplacesItsContent) {
    const std::string dir = tempDir("into");
    std::string big(300000, '\0');
    for (size_t i = 0; i < big.size(); ++i) {
        big[i] = static_cast<char>(i * 7 + i / 256); // binary, NUL bytes included
    }
    ASSERT_TRUE(util::writeFileAtomically(dir + "/big.bin", big, false).ok());
    ASSERT_TRUE(util::writeFileAtomically(dir + "/small.bin", "abc", false).ok());
    ASSERT_TRUE(util::writeFileAtomically(dir + "/empty.bin", "", false).ok());
    std::string buffer = "left over";
    ASSERT_TRUE(util::readWholeFileInto(dir + "/big.bin", buffer).ok());
    EXPECT_EQ(buffer, big);
    ASSERT_TRUE(util::readWholeFileInto(dir + "/small.bin", buffer).ok());
    EXPECT_EQ(buffer, "abc");
    ASSERT_TRUE(util::readWholeFileInto(dir + "/empty.bin", buffer).ok());
    EXPECT_EQ(buffer, "");
    const auto missing = util::readWholeFileInto(dir + "/none.bin", buffer);
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().str().find("none.bin"), std::string::npos) << missing.error().str();
}

TEST(AtomicFile, AWholeFileReadIsTheFileOrAnErrorNamingIt) {
    const std::string dir = tempDir("whole");
    std::string bytes(70000, '\0');
    for (size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = static_cast<char>(i % 251);
    }
    ASSERT_TRUE(util::writeFileAtomically(dir + "/data.bin", bytes, false).ok());
    const auto read = util::readWholeFile(dir + "/data.bin");
    ASSERT_TRUE(read.ok());
    EXPECT_EQ(*read, bytes);
    // A folder opens but cannot be read: an error, not an empty file.
    std::filesystem::create_directories(dir + "/folder.c3d");
    const auto folder = util::readWholeFile(dir + "/folder.c3d");
    ASSERT_FALSE(folder.ok());
    EXPECT_NE(folder.error().str().find("folder.c3d"), std::string::npos) << folder.error().str();
    EXPECT_FALSE(util::readWholeFile(dir + "/none.bin").ok());
}

// SEGMENT=METHOD as `process --method` and the window's method choice resolve it: a segment or
// its side-less name, the method in any case, the alignment and branch kept; anything else
// refused with what was expected.
TEST(Edits, AMethodAssignmentNamesASegmentOrBothSidesAndAMethod) {
    const std::vector<std::string> segments = {"pelvis", "R_thigh", "L_thigh", "R_leg"};
    io::Edits e;
    e.methods["R_leg"].align = AlignMode::Static;
    ASSERT_TRUE(e.setMethodAssignment("R_leg=eb", segments, "thesis").ok());
    EXPECT_EQ(e.getSegmentSettings("R_leg").method, Method::EB);
    EXPECT_EQ(e.getSegmentSettings("R_leg").align, AlignMode::Static); // kept
    ASSERT_TRUE(e.setMethodAssignment("thigh=KS", segments, "thesis").ok());
    EXPECT_EQ(e.getSegmentSettings("R_thigh").method, Method::KS);
    EXPECT_EQ(e.getSegmentSettings("L_thigh").method, Method::KS);
    EXPECT_EQ(e.getSegmentSettings("pelvis").method, Method::TP); // untouched
    const auto noMethod = e.setMethodAssignment("R_leg=XX", segments, "thesis");
    ASSERT_FALSE(noMethod.ok());
    EXPECT_NE(noMethod.error().message.find("--method expects SEGMENT=METHOD (TP"),
              std::string::npos)
        << noMethod.error().message;
    EXPECT_FALSE(e.setMethodAssignment("R_leg", segments, "thesis").ok());
    const auto noSegment = e.setMethodAssignment("shin=TP", segments, "thesis");
    ASSERT_FALSE(noSegment.ok());
    EXPECT_EQ(noSegment.error().message,
              "--method names an unknown segment \"shin\" (the thesis model has pelvis R_thigh "
              "L_thigh R_leg)");
    EXPECT_EQ(e.methods.count("shin"), 0u);
}

// A key one or two edits from a known one is a typo, named with the key it misses ("rates_hz"
// written "rate_hz" used to leave the rates at their defaults silently; "kinnect" gave a raw
// library error), while a user's own keys still survive.
TEST(SessionFiles, AMisspeltKeyIsAnErrorNamingTheKnownOne) {
    const std::string dir = tempDir("typos");
    for (const char* f : {"a.tsv", "b.csv"}) {
        ASSERT_TRUE(util::writeFileAtomically(dir + "/" + f, "x").ok());
    }
    auto session = [&](const std::string& top, const std::string& trial) {
        EXPECT_TRUE(util::writeFileAtomically(
                        dir + "/session.json",
                        R"({"format": "kinframe-session", "version": 1, )" + top +
                            R"("subjects": [{"id": "S01", "trials": [{"movement": "knee_flexion",
                             "repetition": 1, "mb": "a.tsv", )" +
                            trial + R"(}]}]})")
                        .ok());
        return io::loadSession(dir);
    };
    const auto good = session(R"("lab": "gait lab 2", )", R"("kinect": ["b.csv"])");
    ASSERT_TRUE(good.ok()) << good.error().str();
    const struct {
        std::string top, trial, typo, known;
    } cases[] = {
        {R"("rate_hz": {"mb": 100}, )", R"("kinect": ["b.csv"])", "rate_hz", "rates_hz"},
        {"", R"("kinnect": ["b.csv"], "kinect": [])", "kinnect", "kinect"},
        {R"("segmentd": true, )", R"("kinect": ["b.csv"])", "segmentd", "segmented"},
    };
    for (const auto& c : cases) {
        const auto r = session(c.top, c.trial);
        ASSERT_FALSE(r.ok()) << c.typo;
        EXPECT_EQ(r.error().file, dir + "/session.json");
        EXPECT_NE(r.error().str().find("\"" + c.typo + "\""), std::string::npos) << r.error().str();
        EXPECT_NE(r.error().str().find("\"" + c.known + "\""), std::string::npos)
            << r.error().str();
    }
    const std::string edits = dir + "/kinframe.json";
    ASSERT_TRUE(util::writeFileAtomically(edits, R"({"format": "kinframe-edits", "version": 1,
                               "settings": {"kinect_levl": 6}})")
                    .ok());
    const auto e = io::loadEdits(edits);
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().str().find("\"kinect_level\""), std::string::npos) << e.error().str();
    ASSERT_TRUE(util::writeFileAtomically(
                    edits, R"({"format": "kinframe-edits", "version": 1, "lab_notes": {}})")
                    .ok());
    EXPECT_TRUE(io::loadEdits(edits).ok());
}

// A movement naming a joint the model does not have is refused with the model's joints, not
// left silently out of every table.
TEST(SessionFiles, AMovementJointTheModelLacksIsRefused) {
    const std::string dir = tempDir("movement_joint");
    for (const char* f : {"a.tsv", "b.csv"}) {
        ASSERT_TRUE(util::writeFileAtomically(dir + "/" + f, "x").ok());
    }
    ASSERT_TRUE(util::writeFileAtomically(dir + "/session.json", R"({"format": "kinframe-session",
        "version": 1, "movements": [{"id": "squat", "name": "squat", "joints": ["R_hipp"],
        "primary_axis": "xi", "kinect_joint": "RK", "mb_cluster": "RTH"}],
        "subjects": [{"id": "S01", "trials": [{"movement": "squat", "repetition": 1,
        "mb": "a.tsv", "kinect": ["b.csv"]}]}]})")
                    .ok());
    const auto s = io::loadSession(dir);
    ASSERT_TRUE(s.ok()) << s.error().str();
    const auto d = pipeline::prepareSession(*s, io::Edits{}, pipeline::ProcessingOptions{});
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error().str().find("\"R_hipp\""), std::string::npos) << d.error().str();
    EXPECT_NE(d.error().str().find("R_hip,"), std::string::npos) << d.error().str();
}
