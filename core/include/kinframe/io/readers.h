#pragma once
// The one table of readers: format detection (sniffFormat, readRecording), `info`, init's list
// of formats, the fuzz targets and the regression replay all come from it, so a new format is
// one entry here and one reader file.

#include "kinframe/io/motion.h"
#include "kinframe/io/recording.h"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace kinframe::io {

/// What a sniffer sees: the file's first bytes (decompressed), after a UTF-8 BOM, and the first
/// line of them without its line end.
struct SniffInput {
    std::string_view raw;   // before the BOM is removed (binary formats)
    std::string_view head;  // after it
    std::string_view first; // the first line, no CR/LF
};

struct ReaderEntry {
    std::string format;      // Recording::format of what it reads: "trc", "joint-csv" …
    std::string description; // for users: "TRC (OpenSim, Pose2Sim, OpenCap)"
    std::vector<std::string> extensions; // tried when no sniffer recognises the content
    std::function<bool(const SniffInput&)> sniff;
    std::function<Result<Recording>(const std::string& path)> read;
    /// From memory (fuzzing, regressions); empty for a format fuzzed through another entry.
    std::function<Result<Recording>(std::string_view bytes, const std::string& name)> parse;
    /// A table of joint angles rather than points (OpenSim .mot/.sto): read and parse are then
    /// empty and this is set.
    std::function<Result<MotionTable>(std::string_view bytes, const std::string& name)> parseMotion;
    /// The name of its fuzz target and its folder of kept inputs (tests/fuzz/regressions/),
    /// "" when parse is shared with another entry.
    std::string fuzzName;
    /// Its side in a session (session_init places files by it): "mb", "kinect", "angles",
    /// "content" (a TRC or joint CSV, placed by its labels) or "" (no session takes it as it is).
    std::string side;
    /// The tracker of a "kinect" file ("kinect_v2", "azure_kinect", "blazepose33").
    std::string defaultTracker;
};

/// Every reader in the order sniffing tries them.
const std::vector<ReaderEntry>& getReaders();
/// The entry of a format, or nullptr.
const ReaderEntry* findReader(const std::string& format);
/// A table of joint angles read by its entry's parseMotion (chosen by content): an OpenSim
/// storage or a UI-PRMD Vicon angles file; an error for any other file.
Result<MotionTable> readMotionTable(const std::string& path);
/// The entry whose fuzzName is name, or nullptr.
const ReaderEntry* findFuzzReader(const std::string& name);

} // namespace kinframe::io
