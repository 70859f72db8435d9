#pragma once
// The prepared-trial cache (FORMATS.md, Additions): one flat binary file per prepared trial and
// per subject's static preparation, so that opening a session again reads a few megabytes of
// prepared streams instead of parsing every recording. Each file carries the signature of
// everything its content depends on — the KinFrame version, the processing options, the
// session, model and movement definitions, the trial's own edits and every input file's size,
// modification time and a hash of its first and last 64 KiB — and a checksum of its payload;
// a file whose signature differs is rebuilt, one that is damaged is ignored with a warning.
// The same files are what a shard (`process --shard`) hands to `merge`.

#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/util/hash.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace kinframe::pipeline {

using util::Signature; // the one hash of cache signatures and signed files

/// A file's size, modification time and a hash of its first and last 64 KiB, as text; the
/// path itself when the file cannot be read (the preparation will then report why).
std::string getFileSignature(const std::string& path);

/// The folder of a session's cache: KINFRAME_CACHE_DIR/<session hash> when that is set, else
/// <session>/.kinframe-cache when the session folder is writable, else
/// $XDG_CACHE_HOME/kinframe/<session hash> (default ~/.cache).
std::string getCacheDir(const io::Session& session);

/// The cache file of a trial key ("S01/knee_flexion/1") or of a subject's static ("S01").
std::string getTrialCachePath(const std::string& dir, const std::string& key);
std::string getSubjectCachePath(const std::string& dir, const std::string& subject);

/// Binary encodings, with the signature they were prepared under.
std::string encodePreparedTrial(const PreparedTrial& t, const std::string& signature);
std::string encodePreparedSubject(const PreparedSubject& s, const std::string& signature);
/// Decodes a file's content. A signature other than the expected one gives an error "stale";
/// a damaged or truncated file an error naming what is wrong.
Result<PreparedTrial> decodePreparedTrial(std::string_view bytes, const std::string& signature);
Result<PreparedSubject> decodePreparedSubject(std::string_view bytes, const std::string& signature);

/// The analysis cache: the tables of the session's last analysis (one file, replaced by each
/// analysis saved), under the signature of the prepared data and the analysis settings.
std::string getTablesCachePath(const std::string& dir);
std::string encodeCohortTables(const CohortTables& t, const std::string& signature);
/// As decodePreparedTrial: "stale" for another signature, else what is damaged.
Result<CohortTables> decodeCohortTables(std::string_view bytes, const std::string& signature);

} // namespace kinframe::pipeline
