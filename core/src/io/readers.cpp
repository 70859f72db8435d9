#include "kinframe/io/readers.h"

#include "kinframe/io/text.h"

#include <algorithm>
#include <cctype>

namespace kinframe::io {

// Readers without a public header of their own (joint_csv.cpp, pose_json.cpp).
bool sniffJointCsv(std::string_view firstRow);
std::string sniffPoseJson(std::string_view head);

namespace {

bool startsWith(std::string_view s, std::string_view p) {
    return s.substr(0, p.size()) == p;
}

bool isQtmHeader(std::string_view h) {
    for (std::string_view k : {"NO_OF_FRAMES", "NO_OF_MARKERS", "FILE_VERSION", "NO_OF_CAMERAS"}) {
        if (startsWith(h, k)) {
            return true;
        }
    }
    return false;
}

// The number of whitespace-separated numbers of a first row made of numbers only, else 0.
size_t numericFields(const SniffInput& in) {
    if (in.head.find('\n') == std::string_view::npos ||
        in.first.find_first_not_of("0123456789+-.eE \t") != std::string_view::npos) {
        return 0;
    }
    std::vector<std::string_view> f;
    splitWhitespace(in.first, f);
    return f.size();
}

// A UI-PRMD Kinect pair in one input (fuzzing): the positions, a line "#ANGLES#", the angles;
// without that line, the two halves.
Result<Recording> parseUiPrmdPair(std::string_view bytes, const std::string& name) {
    const std::string_view mark = "#ANGLES#\n";
    const size_t at = bytes.find(mark);
    if (at != std::string_view::npos) {
        return parseUiPrmdKinect(bytes.substr(0, at), bytes.substr(at + mark.size()), name);
    }
    return parseUiPrmdKinect(bytes.substr(0, bytes.size() / 2), bytes.substr(bytes.size() / 2),
                             name);
}

std::vector<ReaderEntry> makeReaders() {
    std::vector<ReaderEntry> r;
    // Each entry with its side in a session: "mb" (the reference), "kinect" (the markerless
    // tracker, with its default tracker), "angles" (a trial's own angles, the IK row), "content"
    // (a TRC or joint CSV: the markerless side when its labels are a tracker's joints), or ""
    // (a file no session takes as it is: UI-PRMD's, imported by `import uiprmd`).
    auto add = [&r](ReaderEntry e) { r.push_back(std::move(e)); };
    add({"c3d",
         "C3D",
         {"c3d"},
         [](const SniffInput& in) {
             return in.raw.size() >= 512 && static_cast<unsigned char>(in.raw[1]) == 0x50;
         },
         readC3d,
         parseC3d,
         {},
         "c3d",
         "mb",
         ""});
    add({"trc",
         "TRC (OpenSim, Pose2Sim, OpenCap)",
         {"trc"},
         [](const SniffInput& in) { return startsWith(in.head, "PathFileType"); },
         readTrc,
         parseTrc,
         {},
         "trc",
         "content",
         ""});
    add({"kinframe-kinect",
         "KinFrame Kinect CSV",
         {},
         [](const SniffInput& in) {
             return in.head.find("# kinframe-kinect") != std::string_view::npos ||
                    startsWith(in.head, "time_s,");
         },
         readKinectCsv,
         parseKinectCsv,
         {},
         "kinect_csv",
         "kinect",
         "kinect_v2"});
    add({"qtm-6d",
         "QTM 6D TSV",
         {},
         [](const SniffInput& in) {
             return isQtmHeader(in.head) && in.head.find("\nBODY_NAMES") != std::string_view::npos;
         },
         readQtmTsv,
         {},
         {},
         "",
         "mb",
         ""});
    add({"qtm-tsv",
         "QTM TSV",
         {"tsv"},
         [](const SniffInput& in) { return isQtmHeader(in.head); },
         readQtmTsv,
         parseQtmTsv,
         {},
         "qtm_tsv",
         "mb",
         ""});
    add({"uiprmd-kinect",
         "UI-PRMD Kinect positions and angles",
         {},
         [](const SniffInput& in) { return sniffUiPrmd(in.first) == "uiprmd-kinect"; },
         readUiPrmdKinect,
         parseUiPrmdPair,
         {},
         "uiprmd_kinect",
         "",
         ""});
    add({"uiprmd-vicon",
         "UI-PRMD Vicon positions",
         {},
         [](const SniffInput& in) { return sniffUiPrmd(in.first) == "uiprmd-vicon"; },
         readUiPrmdVicon,
         parseUiPrmdVicon,
         {},
         "uiprmd_vicon",
         "",
         ""});
    add({"uiprmd-vicon-angles",
         "UI-PRMD Vicon angles",
         {},
         [](const SniffInput& in) { return sniffUiPrmd(in.first) == "uiprmd-vicon-angles"; },
         [](const std::string& path) -> Result<Recording> {
             return makeError("a UI-PRMD Vicon angles file (model outputs, not markers): "
                              "KinFrame reads the Vicon positions file beside it (info lists "
                              "this file's angle channels)",
                              path);
         },
         {},
         parseUiPrmdViconAngles,
         "uiprmd_vicon_angles",
         "",
         ""});
    add({"kinectreader-csv",
         "KinectReader CSV",
         {},
         [](const SniffInput& in) {
             const auto commas = std::count(in.first.begin(), in.first.end(), ',');
             return commas >= 100 && !in.first.empty() &&
                    std::isdigit(static_cast<unsigned char>(in.first[0]));
         },
         readKinectReaderCsv,
         parseKinectReaderCsv,
         {},
         "kinectreader_csv",
         "kinect",
         "kinect_v2"});
    add({"ntu-skeleton",
         "NTU RGB+D .skeleton",
         {"skeleton"},
         [](const SniffInput& in) {
             return !in.first.empty() &&
                    in.first.find_first_not_of("0123456789") == std::string_view::npos;
         },
         [](const std::string& p) { return readNtuSkeleton(p); },
         [](std::string_view t, const std::string& n) { return parseNtuSkeleton(t, n); },
         {},
         "ntu_skeleton",
         "kinect",
         "kinect_v2"});
    add({"keraal-kinect",
         "KERAAL Kinect text",
         {},
         [](const SniffInput& in) { return numericFields(in) == 175; },
         readKeraalKinect,
         parseKeraalKinect,
         {},
         "keraal_kinect",
         "kinect",
         "kinect_v2"});
    add({"keraal-vicon",
         "KERAAL Vicon text",
         {},
         [](const SniffInput& in) { return numericFields(in) == 119; },
         readKeraalVicon,
         parseKeraalVicon,
         {},
         "keraal_vicon",
         "mb",
         ""});
    add({"kinect-sdk-text",
         "Kinect SDK text",
         {},
         [](const SniffInput& in) {
             const size_t n = numericFields(in);
             return n == 202 || n == 177;
         },
         readKinectSdkText,
         parseKinectSdkText,
         {},
         "kinect_sdk_text",
         "kinect",
         "kinect_v2"});
    add({"joint-csv",
         "joint CSV (Azure Kinect, MediaPipe, any recorder's named joint columns)",
         {"csv"},
         [](const SniffInput& in) { return sniffJointCsv(in.first); },
         readJointCsv,
         [](std::string_view t, const std::string& n) { return parseJointCsv(t, n); },
         {},
         "joint_csv",
         "content",
         ""});
    add({"azure-kinect-json",
         "Azure Kinect offline_processor JSON",
         {},
         [](const SniffInput& in) { return sniffPoseJson(in.head) == "azure-kinect-json"; },
         readPoseJson,
         parsePoseJson,
         {},
         "pose_json",
         "kinect",
         "azure_kinect"});
    add({"openpose-json",
         "OpenPose 2D keypoint JSON (named, not processed)",
         {},
         [](const SniffInput& in) { return sniffPoseJson(in.head) == "openpose-json"; },
         readPoseJson,
         {},
         {},
         "",
         "",
         ""});
    add({"mediapipe-json",
         "MediaPipe Pose JSON",
         {"json"},
         [](const SniffInput& in) { return sniffPoseJson(in.head) == "mediapipe-json"; },
         readPoseJson,
         {},
         {},
         "",
         "kinect",
         "blazepose33"});
    add({"opensim-storage",
         "OpenSim .mot/.sto joint angles",
         {"mot", "sto"},
         [](const SniffInput& in) { return sniffOpenSimStorage(in.head); },
         {},
         {},
         parseOpenSimStorage,
         "opensim_storage",
         "angles",
         ""});
    return r;
}

} // namespace

const std::vector<ReaderEntry>& getReaders() {
    static const std::vector<ReaderEntry> readers = makeReaders();
    return readers;
}

const ReaderEntry* findReader(const std::string& format) {
    for (const ReaderEntry& e : getReaders()) {
        if (e.format == format) {
            return &e;
        }
    }
    return nullptr;
}

Result<MotionTable> readMotionTable(const std::string& path) {
    const ReaderEntry* e = findReader(sniffFormat(path));
    if (e == nullptr || !e->parseMotion) {
        return makeError("not a table of joint angles (an OpenSim .mot/.sto or a UI-PRMD "
                         "Vicon angles file)",
                         path);
    }
    auto text = readMaybeGzip(path);
    if (!text) {
        return text.error();
    }
    return e->parseMotion(*text, path);
}

const ReaderEntry* findFuzzReader(const std::string& name) {
    for (const ReaderEntry& e : getReaders()) {
        if (!name.empty() && e.fuzzName == name) {
            return &e;
        }
    }
    return nullptr;
}

} // namespace kinframe::io
