#pragma once
// The session manifest (session.json) and the user's edits (kinframe.json), FORMATS.md.

#include "kinframe/model/movements.h"
#include "kinframe/model/segment_frames.h"
#include "kinframe/signal/sync.h"
#include "kinframe/util/result.h"
#include "kinframe/util/settings.h"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace kinframe::io {

struct TrialRef {
    std::string movement;
    int repetition = 1;
    std::string mb;                  // absolute paths once loaded
    std::vector<std::string> kinect; // one or two streams
    std::string truth;               // optional
    /// A markerless tool's own joint angles for the trial (`"angles": "walk.mot"`, an OpenSim
    /// storage in the clock of the trial's first markerless stream): the method row IK.
    std::string angles;
};

struct SubjectRef {
    std::string id;
    std::string staticMb;
    std::vector<std::string> staticKinect;
    std::vector<TrialRef> trials;
};

struct Session {
    std::string folder; // absolute
    std::string name;
    std::string model = "thesis";
    /// The markerless tracker of the Kinect-side files (`tracker`, resources/skeletons):
    /// "kinect_v2" unless set; it decides where a file's labels match several trackers.
    std::string tracker = "kinect_v2";
    std::vector<SubjectRef> subjects;
    std::map<std::string, std::string> markerMap; // KinFrame label → the lab's label
    /// Nominal rates ("mb", "kinect") for recordings without time columns (`rates_hz`).
    std::map<std::string, double> ratesHz;
    /// The streams were started together (`streams_started_together`): lag refinement may run.
    bool streamsStartedTogether = false;
    /// Segments tracked by 6-DoF bodies instead of markers (`bodies`): segment → body name.
    std::map<std::string, std::string> bodies;
    /// Each system's repetitions were cut into their own files, not started together
    /// (`segmented`): the lag between the two is found per repetition from the motion itself and
    /// the comparison cropped to their overlap (events auto writes the overlap's ends).
    bool segmented = false;
    /// Where a body's alignment to its segment comes from (`reference_anchor`): "static" (the
    /// static trial, where there is one), "rest" (the start and end windows of each trial) or
    /// "repetition_start" (the first 0.5 s of each repetition's overlap; the default of a
    /// segmented session).
    std::string referenceAnchor = "static";
    /// The session's own movement definitions (`movements`), used instead of the built-in ones
    /// of resources/movements.json when present.
    std::vector<MovementDef> movements;
    /// The manifest as read (JSON text): saveSession keeps every key KinFrame does not know,
    /// at every depth (subjects by id, trials by movement and repetition).
    std::string sourceJson;

    /// "S01/shoulder_flexion/1"
    static std::string makeTrialKey(const std::string& subject, const TrialRef& t);
    /// The session restricted to the trials whose key keep() accepts; subjects left without a
    /// trial are dropped, the others keep their static trial.
    [[nodiscard]] Session
    selectTrials(const std::function<bool(const std::string& key)>& keep) const;
    /// Path of the edits file beside the manifest.
    [[nodiscard]] std::string getEditsPath() const { return folder + "/kinframe.json"; }
};

/// A folder as a session names it: absolute, normalised, without a trailing '/'.
std::string normaliseSessionFolder(const std::string& folder);

/// Loads a session folder or its session.json; paths are resolved against the folder and
/// checked to exist. Errors name the manifest and the entry at fault.
Result<Session> loadSession(const std::string& folderOrManifest);

/// Writes a manifest (atomically) with paths relative to the session folder.
Status saveSession(const Session& s);

/// Events of one trial in each stream's own clock.
struct TrialEvents {
    std::optional<EventPair> mb;
    std::optional<EventPair> kinect1;
    std::optional<EventPair> kinect2;
    std::string source = "manual"; // or "auto"
    bool operator==(const TrialEvents&) const = default;
};

/// Everything the user edits (kinframe.json). Unknown keys are kept verbatim and written back.
struct Edits {
    std::map<std::string, TrialEvents> events;
    std::map<std::string, SegmentSettings> methods;  // segment name or side-less ("thigh")
    std::map<std::string, std::string> kinectChoice; // trial key → "kinect1" / "kinect2"
    std::vector<std::string> excludedSubjects;
    std::vector<std::string> excludedTrials;
    Settings settings;
    /// The document as read (JSON text): saveEdits keeps every key KinFrame does not know, at
    /// every depth (an event's, a method's, the settings' own unknown keys included).
    std::string preservedJson = "{}";
    std::string readOnlyReason; // set for a file of a newer version: never overwritten

    /// The settings for a segment: its own entry, else the side-less one, else the default.
    [[nodiscard]] SegmentSettings getSegmentSettings(const std::string& segment) const;
    /// "SEGMENT=METHOD" (`kinframe-cli process --method`, the GUI's method choice): a segment
    /// of segments (R_thigh) or a side-less name of one (thigh: both sides), the method by its
    /// name in any case (tp). Sets the method, the segment's alignment and branch kept. The
    /// error says what was expected (modelName names the model in it).
    Status setMethodAssignment(const std::string& assignment,
                               const std::vector<std::string>& segments,
                               const std::string& modelName);
    /// The same edits (what the file preserves and why it is read-only are not edits).
    bool operator==(const Edits& o) const {
        return events == o.events && methods == o.methods && kinectChoice == o.kinectChoice &&
               excludedSubjects == o.excludedSubjects && excludedTrials == o.excludedTrials &&
               settings == o.settings;
    }
};

/// Loads kinframe.json; a missing file gives the defaults. Errors name the file and key.
Result<Edits> loadEdits(const std::string& path);

/// Saves atomically (temporary file, fsync, rename), with the unknown keys preserved.
Status saveEdits(const Edits& edits, const std::string& path);

} // namespace kinframe::io
