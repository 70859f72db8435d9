#pragma once
// A plain recording as every reader returns it (STYLE.md: the file model stays at the IO
// boundary): labels, rate, times, samples in metres, missing mask, events, warnings.

#include "kinframe/geometry/frame.h"
#include "kinframe/util/result.h"

#include <string>
#include <vector>

namespace kinframe::io {

struct RecordingEvent {
    std::string name;
    double timeS = 0.0;
};

struct Recording {
    std::string format; // "qtm-tsv", "qtm-6d", "c3d", "trc", "kinframe-kinect", "ntu-skeleton",
                        // "kinectreader-csv", "keraal-kinect", "keraal-vicon", "kinect-sdk-text"
    std::string file;
    std::vector<std::string> labels;
    double rateHz = 0.0;                // nominal rate (Kinect streams are irregular: see times)
    int firstFrame = 1;                 // number of the first frame in the source file
    std::vector<double> times;          // seconds, one per frame
    std::vector<Vec3> samples;          // frames × labels, frame-major, metres
    std::vector<unsigned char> missing; // frames × labels
    std::vector<int> states;            // Kinect tracking states (frames × labels), else empty
    /// Joint orientations where the file has them (Kinect SDK): unit quaternions stored
    /// (w, x, y, z) whatever the file's order, frames × labels, NaN where missing; else empty.
    std::vector<Eigen::Vector4d> orientations;
    /// 6-DoF bodies (QTM 6D, Vicon targets): each label's rotation body → lab, frames × labels,
    /// NaN where missing; samples then hold the bodies' origins. Empty for marker data.
    std::vector<Mat3> rotations;
    std::vector<RecordingEvent> events;
    std::vector<std::string> warnings;
    std::string sensor;        // Kinect sensor name where the file says it
    bool nominalTimes = false; // the file has no time column: times are frame / rateHz
    int firstDataLine = 0;     // text formats: line of the first data row
    /// The markerless tracker whose skeleton the labels are (resources/skeletons: "kinect_v2",
    /// "azure_kinect", "body25b" …), "" for markers; set by readRecording from the labels or
    /// by a reader whose format fixes it.
    std::string tracker;
    bool imagePlane = false;               // 2D image keypoints in pixels (OpenPose JSON)
    std::string trackerMatch;              // how it was recognised, and any ambiguity
    std::vector<std::string> trackerNotes; // what the skeleton lacks (mapToKinectV2)

    [[nodiscard]] size_t frameCount() const { return times.size(); }
    [[nodiscard]] size_t labelCount() const { return labels.size(); }
    [[nodiscard]] const Vec3& at(size_t frame, size_t label) const {
        return samples[frame * labels.size() + label];
    }
    [[nodiscard]] bool hasOrientations() const { return !orientations.empty(); }
    [[nodiscard]] bool hasBodies() const { return !rotations.empty(); }
    [[nodiscard]] bool isMissing(size_t frame, size_t label) const {
        return missing[frame * labels.size() + label] != 0;
    }
    /// A file without time columns at another nominal rate: times become frame / hz.
    void setNominalRate(double hz) {
        rateHz = hz;
        for (size_t k = 0; k < times.size(); ++k) {
            times[k] = static_cast<double>(k) / hz;
        }
    }
    /// Number of missing samples of one label.
    [[nodiscard]] size_t countMissing(size_t label) const;
};

/// "no time column: nominal N Hz (a session's rates_hz sets the rate)" for a recording whose
/// times are frame / rateHz (nominalTimes), else "": what `info` and a session without rates_hz
/// say of it, from the flag rather than a reader's own line.
std::string describeNominalTimes(const Recording& r);

/// Makes every text of r valid UTF-8 (labels, event names, sensor, warnings): what is not is
/// decoded as Windows-1252. Every reader calls it before returning.
void decodeText(Recording& r);

/// A reader's result with every text UTF-8 (decodeText, and the same for an error's fields):
/// what every public reader returns.
Result<Recording> finishRead(Result<Recording> r);

/// Drops Kinect samples whose timestamp is wild — out of order, or a lone jump far from both
/// neighbours — with a warning naming each one's line (lines[k] is the line of sample k), so
/// that no later step resamples a span the recording does not have.
/// An error (at the first such line) when more than a few samples would go: a clock that runs
/// backwards is refused, not repaired.
Status dropWildTimestamps(Recording& r, const std::vector<int>& lines);

/// Reads any supported recording, choosing the reader by content (then extension).
Result<Recording> readRecording(const std::string& path);

/// The format a file's content looks like, or "" when unknown.
std::string sniffFormat(const std::string& path);

/// Readers of each format (by path, and from memory for tests and fuzzing).
Result<Recording> readQtmTsv(const std::string& path);
Result<Recording> parseQtmTsv(std::string_view text, const std::string& name);
Result<Recording> readTrc(const std::string& path);
Result<Recording> parseTrc(std::string_view text, const std::string& name);
Result<Recording> readKinectCsv(const std::string& path);
Result<Recording> parseKinectCsv(std::string_view text, const std::string& name);
Result<Recording> readNtuSkeleton(const std::string& path, int body = -1);
Result<Recording> parseNtuSkeleton(std::string_view text, const std::string& name, int body = -1);
Result<Recording> readKinectReaderCsv(const std::string& path);
Result<Recording> parseKinectReaderCsv(std::string_view text, const std::string& name);
Result<Recording> readC3d(const std::string& path);
Result<Recording> parseC3d(std::string_view bytes, const std::string& name);
// Pose text with orientations: KERAAL Kinect (25 joints, w x y z), KERAAL Vicon (17 targets
// as 6-DoF bodies, x y z w), and a Kinect v2 SDK text dump (frame, ms, states, x y z w).
// A QTM 6D TSV is read by readQtmTsv (format "qtm-6d", bodies in rotations).
Result<Recording> readKeraalKinect(const std::string& path);
Result<Recording> parseKeraalKinect(std::string_view text, const std::string& name);
Result<Recording> readKeraalVicon(const std::string& path);
Result<Recording> parseKeraalVicon(std::string_view text, const std::string& name);
Result<Recording> readKinectSdkText(const std::string& path);
Result<Recording> parseKinectSdkText(std::string_view text, const std::string& name);

// UI-PRMD (README "A real cohort"): comma-separated, no header, no times (nominal 30 / 100 Hz).
// The Kinect positions file holds the SpineBase (cm) and each other joint's offset in its
// parent's frame; its angles partner (found by name: …/Angles/…_angles.txt[.gz] or beside it)
// the joints' local rotations (degrees, R = Rz·Rx·Ry). Forward kinematics gives the 25 SDK
// joints in camera space, metres (the dataset's three extra points dropped, the hands, hand
// tips and thumbs absent), each SDK joint's orientation the rotation of its parent (the frame
// its offset is given in) in camera space. Either file of the pair may be given. An error in
// the angles names anglesName (name when empty), the file it is in.
Result<Recording> readUiPrmdKinect(const std::string& path);
Result<Recording> parseUiPrmdKinect(std::string_view positions, std::string_view angles,
                                    const std::string& name, const std::string& anglesName = {});
/// The partner of a UI-PRMD Kinect positions or angles file, "" when none exists.
std::string findUiPrmdPartner(const std::string& path);
/// UI-PRMD Vicon positions: the 39 Plug-in Gait markers, mm.
Result<Recording> readUiPrmdVicon(const std::string& path);
Result<Recording> parseUiPrmdVicon(std::string_view text, const std::string& name);
/// "uiprmd-kinect", "uiprmd-vicon", "uiprmd-vicon-angles" for a first row that looks like
/// one, else "".
std::string sniffUiPrmd(std::string_view firstRow);

/// A CSV of named joint columns from any recorder (FORMATS "Joint CSV": Azure Kinect CSV,
/// MediaPipe CSV, `SpineBase.x` / `SpineBase_X` / `PELVIS (x)` columns, optional state or
/// confidence per joint, `,` or `;`, time in s, ms, µs or clock time). Given a positions file
/// whose name holds "positions" and an orientations partner beside it ("…orientations…", w x y
/// z columns), both are read. Labels stay the file's joint names (readRecording names the
/// tracker).
Result<Recording> readJointCsv(const std::string& path);
Result<Recording> parseJointCsv(std::string_view text, const std::string& name,
                                std::string_view orientations = {},
                                const std::string& orientationsName = {});
/// The Azure Kinect offline_processor JSON and the MediaPipe Pose JSON (FORMATS).
Result<Recording> readPoseJson(const std::string& path);
Result<Recording> parsePoseJson(std::string_view text, const std::string& name);

/// Writers (atomic: temporary file in the same folder, fsync, rename).
Status writeTrc(const Recording& r, const std::string& path);
Status writeKinectCsv(const Recording& r, const std::string& path);
Status writeQtmTsv(const Recording& r, const std::string& path);
/// The Azure Kinect CSV pair as PyMoCapViewer writes it (FORMATS): `;`, a µs timestamp,
/// body_idx, per joint a confidence level (2 where tracked, 0 where missing) and x y z in mm;
/// the orientations file w x y z per joint.
Status writeAzureKinectCsv(const Recording& r, const std::string& positionsPath,
                           const std::string& orientationsPath);
/// The MediaPipe Pose CSV of FORMATS: frame,time_s, then NAME_x,NAME_y,NAME_z,NAME_visibility.
Status writeMediaPipeCsv(const Recording& r, const std::string& path);

/// C3D processor types (the parameter section's fourth byte: 84, 85, 86).
enum class C3dProcessor { Intel, Dec, Mips };
struct C3dWriteOptions {
    C3dProcessor processor = C3dProcessor::Intel;
    bool floatData = true; // false: int16 coordinates with a positive POINT:SCALE
};
/// A C3D file of the recording's points in millimetres (POINT group; no analog data); missing
/// samples have residual −1. Refuses more than 65,535 points or a non-positive rate.
Status writeC3d(const Recording& r, const std::string& path, const C3dWriteOptions& options = {});
/// The bytes writeC3d writes.
Result<std::string> formatC3d(const Recording& r, const C3dWriteOptions& options = {});

/// The 25 Kinect SDK joint names in JointType order.
const std::vector<std::string>& getKinectJointNames();

} // namespace kinframe::io
