#pragma once
// The prepared-data cache of a session's preparation (README "The cache"): the signatures that
// decide whether a cached subject or trial is current, reading and writing its file, and the
// read-ahead that asks the system for a trial's files before they are needed.

#include "kinframe/pipeline/session_data.h"
#include "kinframe/pipeline/trial_cache.h"

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kinframe::pipeline::detail {

class PreparationCache {
  public:
    /// With options.useCache, the cache folder (made if missing) and the signature of what
    /// every file depends on: KinFrame's build, the processing options, the session, model and
    /// movement files. Warnings (damaged or unwritable files) go to warnings.
    PreparationCache(const io::Session& session, const ProcessingOptions& options,
                     std::vector<std::string>& warnings);

    [[nodiscard]] bool enabled() const { return m_options.useCache; }
    [[nodiscard]] const std::string& getDir() const { return m_dir; }
    [[nodiscard]] const std::string& getCommonSignature() const { return m_common; }
    /// A subject's static inputs (its files hashed).
    [[nodiscard]] std::string signSubject(const io::SubjectRef& ref) const;
    /// A trial's inputs on top of its subject's: its files, and the edits preparation reads
    /// (its events, its Kinect choice).
    [[nodiscard]] std::string signTrial(const std::string& subjectSignature, const io::TrialRef& t,
                                        const std::string& key, const io::Edits& edits) const;

    /// The value from the cache file at path when it is current under sig (fromCache set),
    /// else prepare()'s, written there; without the cache, simply prepare()'s.
    template <class Decode, class Encode, class Prepare>
    auto through(const std::string& path, const std::string& sig, const Decode& decode,
                 const Encode& encode, const Prepare& prepare, bool& fromCache) {
        fromCache = false;
        if (!m_options.useCache) {
            return prepare();
        }
        auto cached = read(path, [&](std::string_view b) { return decode(b, sig); });
        if (cached) {
            fromCache = true;
            ++m_hits;
            return decltype(prepare())(std::move(*cached));
        }
        auto r = prepare();
        if (r) {
            write(path, encode(*r, sig));
            ++m_misses;
        }
        return r;
    }

    [[nodiscard]] size_t getHits() const { return m_hits; }
    [[nodiscard]] size_t getMisses() const { return m_misses; }

  private:
    // A cached file's content when it is there and current (in the cache folder, else in one
    // of the extra folders: then copied into it); a damaged one is reported.
    template <class Decode> auto readOne(const std::string& path, const Decode& decode) {
        using T = std::decay_t<decltype(*decode(std::string_view{}))>;
        std::optional<T> out;
        thread_local std::string bytes; // one buffer per thread for every file it reads
        if (!readBytes(path, bytes)) {
            return out;
        }
        auto decoded = decode(std::string_view(bytes));
        if (decoded) {
            out = std::move(*decoded);
        } else if (decoded.error().message != "stale") {
            warn(path + ": ignored (" + decoded.error().message + "), prepared again");
        }
        return out;
    }
    template <class Decode> auto read(const std::string& path, const Decode& decode) {
        auto out = readOne(path, decode);
        for (size_t i = 0; !out && i < m_options.extraCacheDirs.size(); ++i) {
            const std::string other = getExtraPath(i, path);
            out = readOne(other, decode);
            if (out) {
                copyInto(other, path);
            }
        }
        return out;
    }
    static bool readBytes(const std::string& path, std::string& bytes);
    [[nodiscard]] std::string getExtraPath(size_t i, const std::string& path) const;
    static void copyInto(const std::string& from, const std::string& to);
    void write(const std::string& path, const std::string& bytes);
    void warn(const std::string& w);

    const ProcessingOptions& m_options;
    std::vector<std::string>& m_warnings;
    std::mutex m_mutex;
    std::string m_dir;
    std::string m_common;
    std::atomic<size_t> m_hits{0}, m_misses{0};
};

/// Read-ahead: a trial's files (its cache file when there is one, else its recordings) are
/// advised to the system kAhead trials before they are read, so that what is not in memory
/// comes from the disk while the trials before it are prepared.
class ReadAhead {
  public:
    static constexpr size_t kAhead = 16;
    /// paths(i): the files of trial i, in the order trials are numbered.
    explicit ReadAhead(std::function<std::vector<std::string>(size_t)> paths)
        : m_paths(std::move(paths)) {}
    /// The trial a loop over group reaches at position gi asks for the one kAhead further.
    void advance(const std::vector<size_t>& group, size_t gi) const;
    /// A group's first trials, and those where the second of two halves starts (a parallel
    /// loop's threads begin at both).
    void start(const std::vector<size_t>& group) const;

  private:
    std::function<std::vector<std::string>(size_t)> m_paths;
};

} // namespace kinframe::pipeline::detail
