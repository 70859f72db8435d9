#pragma once
// A new session from a folder of recordings (`kinframe-cli init`, the new-session wizard):
// every file identified by content, placed by a path pattern (subject, movement, repetition,
// device), MB files paired with their Kinect files, static trials found, movement names matched
// to the movement ids, and the marker map proposed from the static trials' labels.

#include "kinframe/io/session.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/marker_match.h"
#include "kinframe/model/movements.h"

#include <string>
#include <vector>

namespace kinframe::io {

struct InitOptions {
    /// "{subject}/{movement}/{repetition}/{device}" and the like (placeholders {subject},
    /// {movement}, {repetition}, {device}; '*' any text within a folder name); empty: the
    /// common layouts (getDefaultInitPatterns).
    std::string pattern;
    std::string model = "thesis";
    /// Propose the preset from the labels: of thesis, isb and plugin_gait the one that leaves
    /// the fewest segments unavailable (model on a tie), with a note saying so.
    bool proposeModel = false;
    std::vector<MovementDef> movements; // empty: resources/movements.json
};

/// One file of the folder and where it went.
struct FoundFile {
    std::string path;    // relative to the folder
    std::string format;  // sniffFormat's name, "" when not a recording
    std::string device;  // "mb", "kinect" or "angles" (from content), "" when not a recording
    std::string tracker; // the markerless tracker of a Kinect-side file ("kinect_v2" …)
    std::string subject;
    std::string movement; // a movement id, "static", or the name as the path gives it
    int repetition = 0;   // 0: not given
    int kinectIndex = 0;  // 1 or 2 for Kinect files
    bool isStatic = false;
    bool placed = false;
    std::string reason; // why it was not placed, or how it was placed (notes)
};

/// A trial row as the wizard's table shows and edits it.
struct FoundTrial {
    std::string subject;
    std::string movement; // id, or "static"
    int repetition = 1;
    std::string mb;                  // relative path
    std::vector<std::string> kinect; // relative paths, kinect1 first
    std::string angles;              // a markerless tool's own angles (.mot), relative; or ""
    bool isStatic = false;
    bool excluded = false;
    std::string note; // "static by least motion", "repetition from file order"
};

struct InitResult {
    std::string folder; // absolute
    std::vector<FoundFile> files;
    std::vector<FoundTrial> trials; // statics and trials, by subject
    std::string model;
    /// The tracker of the Kinect-side files ("kinect_v2" unless they are another's; the most
    /// common one when they differ, with a note).
    std::string tracker = "kinect_v2";
    /// Marker map proposed from the first static trial's labels (every static's labels when
    /// they differ: the union is matched).
    MarkerMapProposal markers;
    std::vector<std::string> staticLabels; // the labels the proposal was made from
    /// Segments whose markers the proposal leaves unmatched: segment → "no RANKM, RANKL".
    std::map<std::string, std::string> unavailableSegments;
    /// Where each of staticLabels is in the first static trial (its first frame where most
    /// labels are tracked; NaN for a label missing there): the wizard's 3D preview.
    std::vector<Vec3> staticPositions;
    std::vector<std::string> notes;
    [[nodiscard]] size_t countUnplaced() const;
    [[nodiscard]] size_t countTrials() const; // placed, not static, not excluded
};

/// The default patterns, tried in turn (the best-scoring reading of a path wins).
const std::vector<std::string>& getDefaultInitPatterns();

/// A movement id for a name as labs write it ("KneeFlex", "knee flexion", "kflex" →
/// knee_flexion; "static", "standing", "calib" → "static"): each word of the id must be
/// abbreviated, in order, by a part of the name. Empty when no id or more than one matches
/// (then candidates, when given, lists them).
std::string matchMovementName(const std::string& name, const std::vector<MovementDef>& movements,
                              std::vector<std::string>* candidates = nullptr);

/// Scans folder recursively. An error only when the folder cannot be read or the pattern is
/// malformed; what cannot be placed is in files, with its reason.
Result<InitResult> scanRecordingsFolder(const std::string& folder, const InitOptions& options);

/// The presets a session can name (resources/models).
const std::vector<std::string>& getModelPresets();

/// Proposes the marker map again for another model preset (or after the labels changed), and
/// the segments it leaves unavailable.
Status updateInitModel(InitResult& r, const std::string& model);

/// The segments a marker map (model marker → file label, a label "" for none) leaves without
/// their markers: segment → "no RANKM".
Result<std::map<std::string, std::string>>
findInitUnavailableSegments(const std::string& model,
                            const std::map<std::string, std::string>& matched);

/// The session's marker_map from an edited map (model marker → file label, "" for none): a
/// label other than the marker's own name (a subject prefix left out) is stored; a marker set
/// to none whose own name is among the labels is stored as "", so that it is not found by name.
std::map<std::string, std::string>
makeInitMarkerMap(const InitResult& r, const std::map<std::string, std::string>& edited);

/// The session the trials describe (paths absolute, folder = sessionFolder, marker_map from
/// the proposal or the edited map given).
Session makeInitSession(const InitResult& r, const std::string& sessionFolder,
                        const std::map<std::string, std::string>& markerMap);

/// Places a file that was not placed (files[fileIndex]) by hand, into the trial of subject,
/// movement ("static" for the static trial) and repetition, made when there is none: as its MB
/// file or as its next Kinect file, as the file's content says. An error (nothing changed) when
/// the file is not a recording, is already placed, the movement is unknown, or the trial has
/// that file already (an MB file, or two Kinect files).
Status assignInitFile(InitResult& r, size_t fileIndex, const std::string& subject,
                      const std::string& movement, int repetition,
                      const std::vector<MovementDef>& movements);

/// The table `init` prints: the trials per subject, the unplaced files with their reasons,
/// the marker map and the model markers left unmatched.
std::string formatInitReport(const InitResult& r);

} // namespace kinframe::io
