#include "kinframe/pipeline/trial_cache.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <type_traits>
#include <unistd.h>

namespace kinframe::pipeline {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMagicTrial = "KINFRAME-TRIAL-CACHE 8\n";
constexpr std::string_view kMagicSubject = "KINFRAME-SUBJECT-CACHE 2\n";
constexpr std::string_view kMagicTables = "KINFRAME-ANALYSIS-CACHE 5\n";
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Mat3) == 9 * sizeof(double));

// Appends values in the machine's byte order (a cache is read where it was written).
class Writer {
  public:
    template <class T> void put(const T& v) {
        static_assert(std::is_arithmetic_v<T>);
        m_out.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    void put(bool v) { put(static_cast<uint8_t>(v ? 1 : 0)); }
    void put(const std::string& s) {
        put(static_cast<uint64_t>(s.size()));
        m_out += s;
    }
    void put(const Vec3& v) { raw(v.data(), 3); }
    void put(const Mat3& m) { raw(m.data(), 9); }
    void put(const EventPair& e) {
        put(e.startS);
        put(e.endS);
    }
    void put(const StaticReference& r) {
        put(r.n);
        put(r.R_tp);
        put(r.valid);
        put(r.R_ks);
    }
    void put(const RigidFit& f) {
        put(f.R);
        put(f.t);
        put(f.scale);
        put(f.rms);
        put(f.valid);
    }
    void put(const UniformStream& s) {
        put(s.t0);
        put(static_cast<uint64_t>(s.samples));
        put(static_cast<uint64_t>(s.points));
        put(s.data);
    }
    void put(const ClusterCalibration& c) {
        put(c.U_i);
        for (const Vec3& m : c.markersLocal) {
            put(m);
        }
        put(c.landmarkIndices);
        put(c.landmarksLocal);
        put(c.samplesUsed);
    }
    // Vectors of doubles, Vec3 and Mat3 as one block; others element by element.
    template <class T> void put(const std::vector<T>& v) {
        put(static_cast<uint64_t>(v.size()));
        if constexpr (std::is_same_v<T, Vec3>) {
            raw(v.empty() ? nullptr : v.front().data(), 3 * v.size());
        } else if constexpr (std::is_same_v<T, Mat3>) {
            raw(v.empty() ? nullptr : v.front().data(), 9 * v.size());
        } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
            m_out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
        } else {
            for (const auto& x : v) {
                put(static_cast<const T&>(x));
            }
        }
    }
    void put(const std::vector<bool>& v) {
        put(static_cast<uint64_t>(v.size()));
        for (bool b : v) {
            put(b);
        }
    }
    [[nodiscard]] std::string take() { return std::move(m_out); }
    void reserve(size_t bytes) { m_out.reserve(bytes); }
    void append(std::string_view bytes) { m_out.append(bytes); }
    [[nodiscard]] size_t size() const { return m_out.size(); }
    [[nodiscard]] std::string_view view(size_t at, size_t bytes) const {
        return std::string_view(m_out).substr(at, bytes);
    }
    /// Overwrites the number put at `at` (a placeholder put before what it counts).
    void patch(size_t at, uint64_t v) { std::memcpy(m_out.data() + at, &v, sizeof v); }

  private:
    void raw(const double* p, size_t n) {
        if (n > 0) {
            m_out.append(reinterpret_cast<const char*>(p), n * sizeof(double));
        }
    }
    std::string m_out;
};

// Reads what Writer wrote; every read is bounds-checked, the first failure sticks.
class Reader {
  public:
    explicit Reader(std::string_view in) : m_in(in) {}
    [[nodiscard]] bool ok() const { return m_ok; }
    [[nodiscard]] bool atEnd() const { return m_pos == m_in.size(); }

    template <class T> void get(T& v) {
        static_assert(std::is_arithmetic_v<T>);
        if (!take(&v, sizeof v)) {
            v = T{};
        }
    }
    void get(bool& v) {
        uint8_t b = 0;
        get(b);
        m_ok = m_ok && b <= 1;
        v = b == 1;
    }
    void get(std::string& s) {
        const uint64_t n = count(1);
        s.assign(n, '\0');
        if (n > 0) {
            take(s.data(), n);
        }
    }
    void get(Vec3& v) { take(v.data(), 3 * sizeof(double)); }
    void get(Mat3& m) { take(m.data(), 9 * sizeof(double)); }
    void get(EventPair& e) {
        get(e.startS);
        get(e.endS);
    }
    void get(StaticReference& r) {
        get(r.n);
        get(r.R_tp);
        get(r.valid);
        get(r.R_ks);
    }
    void get(RigidFit& f) {
        get(f.R);
        get(f.t);
        get(f.scale);
        get(f.rms);
        get(f.valid);
    }
    void get(UniformStream& s) {
        get(s.t0);
        uint64_t samples = 0, points = 0;
        get(samples);
        get(points);
        s.samples = static_cast<size_t>(samples);
        s.points = static_cast<size_t>(points);
        get(s.data);
        m_ok = m_ok && s.data.size() == s.samples * s.points;
    }
    void get(ClusterCalibration& c) {
        get(c.U_i);
        for (Vec3& m : c.markersLocal) {
            get(m);
        }
        get(c.landmarkIndices);
        get(c.landmarksLocal);
        get(c.samplesUsed);
    }
    template <class T> void get(std::vector<T>& v) {
        const uint64_t n = count(std::is_same_v<T, Vec3>   ? 3 * sizeof(double)
                                 : std::is_same_v<T, Mat3> ? 9 * sizeof(double)
                                 : std::is_arithmetic_v<T> ? sizeof(T)
                                                           : 1);
        v.clear();
        v.resize(n);
        if constexpr (std::is_same_v<T, Vec3> || std::is_same_v<T, Mat3>) {
            if (n > 0) {
                take(v.front().data(), n * sizeof(T));
            }
        } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
            if (n > 0) {
                take(v.data(), n * sizeof(T));
            }
        } else {
            for (auto& x : v) {
                get(x);
            }
        }
    }
    void get(std::vector<bool>& v) {
        const uint64_t n = count(1);
        v.assign(n, false);
        for (size_t i = 0; i < n; ++i) {
            bool b = false;
            get(b);
            v[i] = b;
        }
    }

    /// A length prefix, refused when its elements could not fit in what is left.
    uint64_t count(size_t minBytesEach) {
        uint64_t n = 0;
        get(n);
        if (!m_ok || n > (m_in.size() - m_pos) / std::max<size_t>(1, minBytesEach)) {
            m_ok = false;
            return 0;
        }
        return n;
    }

  private:
    bool take(void* dst, size_t n) {
        if (!m_ok || n > m_in.size() - m_pos) {
            m_ok = false;
            return false;
        }
        std::memcpy(dst, m_in.data() + m_pos, n);
        m_pos += n;
        return true;
    }
    std::string_view m_in;
    size_t m_pos = 0;
    bool m_ok = true;
};

// One list of fields for both directions, so that what is written is what is read: the archive
// is a Writer (fields read-only) or a Reader (fields filled).
struct Put {
    static constexpr bool kReading = false;
    Writer& w;
    template <class T> void operator()(const T& v) { w.put(v); }
    void operator()(const size_t& v) { w.put(static_cast<uint64_t>(v)); }
};
struct Get {
    static constexpr bool kReading = true;
    Reader& r;
    template <class T> void operator()(T& v) { r.get(v); }
    void operator()(size_t& v) {
        uint64_t x = 0;
        r.get(x);
        v = static_cast<size_t>(x);
    }
};

template <class A, class Trial> void visitTrial(A& a, Trial& t) {
    a(t.key);
    a(t.subject);
    a(t.movement);
    a(t.repetition);
    a(t.subjectIndex);
    a(t.movementIndex);
    a(t.excluded);
    a(t.mbEvents);
    a(t.kinectEvents);
    a(t.eventsAuto);
    a(t.chosenKinect);
    a(t.choiceOverridden);
    a(t.kinectCorrelation);
    a(t.mbFrames);
    a(t.mbFlags);
    a(t.kinectNorm);
    a(t.ikAngles);
    a(t.quality.mbSamplesFilled);
    a(t.quality.kinectSamplesFilled);
    a(t.quality.kinectInferred);
    a(t.quality.kinectDuplicates);
    a(t.quality.longGaps);
    a(t.quality.warnings);
    a(t.quality.notes);
    a(t.truthPath);
    a(t.repCluster);
    a(t.repKinectJoint);
    a(t.reference);
    a(t.kinectLagS);
    a(t.lagRefined);
    a(t.syncR);
    a(t.unavailable);
    a(t.restRef);
    a(t.kinectToMb);
    a(t.registrationRmsMm);
    a(t.anchor);
    a(t.alignSamplesSkipped);
    a(t.mbFull);
    a(t.kinectFull);
    a(t.bodiesFull);
    a(t.bodyLabels);
}

template <class A, class Subject> void visitSubject(A& a, Subject& s) {
    a(s.id);
    a(s.calibration);
    a(s.calibrated);
    a(s.staticRef);
    a(s.staticMbFirst);
    a(s.staticKinectFirst);
    a(s.bodyAlign);
    a(s.unavailable);
}

// A list of values, its length first; each element's fields listed by each(a, element).
template <class A, class V, class Each> void visitList(A& a, V& v, const Each& each) {
    uint64_t n = v.size();
    if constexpr (A::kReading) {
        n = a.r.count(1);
        v.clear();
        v.resize(static_cast<size_t>(n));
    } else {
        a(n);
    }
    for (auto& x : v) {
        each(a, x);
    }
}

template <class A, class T> void visitSummary(A& a, T& s) {
    a(s.mean);
    a(s.sd);
    a(s.n);
    a(s.excluded);
}

template <class A, class T> void visitBlandAltman(A& a, T& b) {
    a(b.n);
    for (auto* v : {&b.bias, &b.sd, &b.loaLow, &b.loaHigh, &b.biasCiLow, &b.biasCiHigh,
                    &b.loaLowCiLow, &b.loaLowCiHigh, &b.loaHighCiLow, &b.loaHighCiHigh}) {
        a(*v);
    }
}

template <class A, class T> void visitCurve(A& a, T& c) {
    a(c.mean);
    a(c.sd);
    a(c.n);
}

template <class A, class T> void visitStatRow(A& a, T& r) {
    a(r.movement);
    a(r.joint);
    a(r.method);
    a(r.axis);
    visitSummary(a, r.r);
    visitSummary(a, r.rmse);
    visitSummary(a, r.geo);
    a(r.outliers);
    a(r.jumpTrials);
    a(r.impossible);
    visitBlandAltman(a, r.pooled);
    visitBlandAltman(a, r.rom);
    for (auto* icc : {&r.romIcc.icc21, &r.romIcc.icc31}) {
        a(icc->value);
        a(icc->ciLow);
        a(icc->ciHigh);
    }
    a(r.romKinect);
    a(r.romMb);
    a(r.spm.n);
    a(r.spm.fwhm);
    a(r.spm.threshold);
    a(r.spm.t);
    visitList(a, r.spm.clusters, [](auto& b, auto& c) {
        b(c.start);
        b(c.end);
        b(c.p);
        b(c.sign);
    });
}

template <class A, class Tables> void visitTables(A& a, Tables& t) {
    visitList(a, t.curves, [](auto& b, auto& c) {
        b(c.movement);
        b(c.joint);
        b(c.system);
        b(c.method);
        b(c.axis);
        visitCurve(b, c.curve);
    });
    visitList(a, t.stats, [](auto& b, auto& r) { visitStatRow(b, r); });
    visitList(a, t.ranking, [](auto& b, auto& r) {
        b(r.segment);
        b(r.joint);
        b(r.movement);
        b(r.method);
        b(r.rank);
        b(r.rankR);
        b(r.rankRmse);
        b(r.rankGeo);
        b(r.meanR);
        b(r.meanRmse);
        b(r.meanGeo);
        b(r.score);
        b(r.bootstrapWins);
        b(r.recommended);
        b(r.note);
    });
    visitList(a, t.pairScores, [](auto& b, auto& s) {
        b(s.movement);
        b(s.joint);
        b(s.parentMethod);
        b(s.childMethod);
        b(s.subject);
        b(s.geo);
        b(s.rmse);
    });
    std::vector<std::pair<std::string, std::string>> pairs(t.recommendation.begin(),
                                                           t.recommendation.end());
    visitList(a, pairs, [](auto& b, auto& p) {
        b(p.first);
        b(p.second);
    });
    if constexpr (A::kReading) {
        t.recommendation = {pairs.begin(), pairs.end()};
    }
}

constexpr size_t kFrameReserve = size_t{1} << 19; // a trial's file, with room

// magic, signature, payload, then the payload's own hash.
template <class Fill>
std::string frame(std::string_view magic, const std::string& signature, const Fill& fill) {
    // Written in place: the payload's size is patched in once it is known (a trial's file is a
    // third of a megabyte, which copying twice more cost a tenth of the cache's writing).
    Writer w;
    w.reserve(kFrameReserve);
    w.append(magic);
    w.put(signature);
    const size_t sizeAt = w.size();
    w.put(uint64_t{0});
    const size_t payloadAt = w.size();
    fill(w);
    const uint64_t payloadSize = w.size() - payloadAt;
    w.patch(sizeAt, payloadSize);
    w.put(Signature().add(w.view(payloadAt, payloadSize)).getValue());
    return w.take();
}

// The payload of a framed file, or why it cannot be used.
Result<std::string_view> unframe(std::string_view bytes, std::string_view magic,
                                 const std::string& signature) {
    if (bytes.substr(0, magic.size()) != magic) {
        return makeError("not a KinFrame cache file of this version");
    }
    Reader r(bytes.substr(magic.size()));
    std::string stored;
    uint64_t size = 0;
    r.get(stored);
    r.get(size);
    if (!r.ok()) {
        return makeError("damaged cache file: truncated header");
    }
    const size_t headerSize = magic.size() + sizeof(uint64_t) + stored.size() + sizeof(uint64_t);
    if (stored != signature) {
        return makeError("stale");
    }
    if (size + sizeof(uint64_t) != bytes.size() - headerSize) {
        return makeError("damaged cache file: " + std::to_string(bytes.size()) +
                         " bytes where the header promises " +
                         std::to_string(headerSize + size + sizeof(uint64_t)));
    }
    const std::string_view payload = bytes.substr(headerSize, size);
    uint64_t hash = 0;
    std::memcpy(&hash, bytes.data() + headerSize + size, sizeof hash);
    if (hash != Signature().add(payload).getValue()) {
        return makeError("damaged cache file: checksum mismatch");
    }
    return payload;
}

std::string hashPath(const std::string& p) {
    return Signature().add(p).getHex();
}

bool isWritableDir(const std::string& dir) {
    return ::access(dir.c_str(), W_OK) == 0;
}

std::string safeName(const std::string& key) {
    std::string out;
    for (char c : key) {
        out += (c == '/' || c == '\\' || c == ':') ? '~' : c;
    }
    return out;
}

} // namespace

std::string getFileSignature(const std::string& path) {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec) {
        return path + "|unreadable";
    }
    const auto mtime = fs::last_write_time(path, ec).time_since_epoch().count();
    std::ifstream f(path, std::ios::binary);
    constexpr size_t kBlock = 64 * 1024;
    std::string head(std::min<uintmax_t>(size, kBlock), '\0');
    f.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::string tail;
    if (size > kBlock) {
        tail.assign(std::min<uintmax_t>(size - kBlock, kBlock), '\0');
        f.seekg(static_cast<std::streamoff>(size - tail.size()));
        f.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    }
    Signature s;
    s.add(head).add(tail).add(static_cast<int64_t>(size)).add(static_cast<int64_t>(mtime));
    return std::to_string(size) + ":" + std::to_string(mtime) + ":" + s.getHex();
}

std::string getCacheDir(const io::Session& session) {
    if (const char* env = std::getenv("KINFRAME_CACHE_DIR"); env != nullptr && *env != '\0') {
        return (fs::path(env) / hashPath(session.folder)).string();
    }
    if (isWritableDir(session.folder)) {
        return (fs::path(session.folder) / ".kinframe-cache").string();
    }
    std::string base;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
        base = xdg;
    } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        base = std::string(home) + "/.cache";
    } else {
        base = "/tmp";
    }
    return (fs::path(base) / "kinframe" / hashPath(session.folder)).string();
}

std::string getTrialCachePath(const std::string& dir, const std::string& key) {
    return (fs::path(dir) / (safeName(key) + ".trial")).string();
}

std::string getSubjectCachePath(const std::string& dir, const std::string& subject) {
    return (fs::path(dir) / (safeName(subject) + ".static")).string();
}

std::string getTablesCachePath(const std::string& dir) {
    return (fs::path(dir) / "analysis.tables").string();
}

namespace {

// A value framed under its signature, its fields listed by visit (visitTrial, visitSubject).
template <class T, class Visit>
std::string encodeWith(std::string_view magic, const T& value, const std::string& signature,
                       const Visit& visit) {
    return frame(magic, signature, [&](Writer& w) {
        Put put{w};
        visit(put, value);
    });
}

template <class T, class Visit>
Result<T> decodeWith(std::string_view bytes, std::string_view magic, const std::string& signature,
                     const Visit& visit) {
    auto payload = unframe(bytes, magic, signature);
    if (!payload) {
        return payload.error();
    }
    Reader r(*payload);
    T value;
    Get get{r};
    visit(get, value);
    if (!r.ok() || !r.atEnd()) {
        return makeError("damaged cache file: its content does not parse");
    }
    return value;
}

const auto kVisitTables = [](auto& a, auto& t) { visitTables(a, t); };
const auto kVisitTrial = [](auto& a, auto& t) { visitTrial(a, t); };
const auto kVisitSubject = [](auto& a, auto& s) { visitSubject(a, s); };

} // namespace

std::string encodePreparedTrial(const PreparedTrial& t, const std::string& signature) {
    return encodeWith(kMagicTrial, t, signature, kVisitTrial);
}

std::string encodePreparedSubject(const PreparedSubject& s, const std::string& signature) {
    return encodeWith(kMagicSubject, s, signature, kVisitSubject);
}

Result<PreparedTrial> decodePreparedTrial(std::string_view bytes, const std::string& signature) {
    return decodeWith<PreparedTrial>(bytes, kMagicTrial, signature, kVisitTrial);
}

Result<PreparedSubject> decodePreparedSubject(std::string_view bytes,
                                              const std::string& signature) {
    return decodeWith<PreparedSubject>(bytes, kMagicSubject, signature, kVisitSubject);
}

std::string encodeCohortTables(const CohortTables& t, const std::string& signature) {
    return encodeWith(kMagicTables, t, signature, kVisitTables);
}

Result<CohortTables> decodeCohortTables(std::string_view bytes, const std::string& signature) {
    return decodeWith<CohortTables>(bytes, kMagicTables, signature, kVisitTables);
}

} // namespace kinframe::pipeline
