#include "preparation_cache.h"

#include "kinframe/build_id.h"
#include "kinframe/model/body_model.h"
#include "kinframe/model/movements.h"
#include "kinframe/util/files.h"
#include "kinframe/version.h"

#include <algorithm>
#include <filesystem>

namespace kinframe::pipeline::detail {

PreparationCache::PreparationCache(const io::Session& session, const ProcessingOptions& options,
                                   std::vector<std::string>& warnings)
    : m_options(options), m_warnings(warnings) {
    if (!options.useCache) {
        return;
    }
    m_dir = options.cacheDir.empty() ? getCacheDir(session) : options.cacheDir;
    std::error_code made;
    std::filesystem::create_directories(m_dir, made);
    Signature g;
    g.add(kVersion)
        .add(kBuildId)
        .add(options.filter)
        .add(options.mbWavelet.wavelet)
        .add(static_cast<int64_t>(options.mbWavelet.level))
        .add(options.kinectWavelet.wavelet)
        .add(static_cast<int64_t>(options.kinectWavelet.level))
        .add(static_cast<int64_t>(options.clusterFit))
        .add(options.filter == "butterworth" ? options.butterworthCutoffHz : 0.0)
        .add(static_cast<int64_t>(options.keepFullRate))
        .add(getFileSignature(session.folder + "/session.json"))
        .add(getFileSignature(getDefaultModelsDir() + "/body.json"))
        .add(getFileSignature(getDefaultModelsDir() + "/" + session.model + ".json"))
        .add(getFileSignature(getDefaultMovementsPath()));
    m_common = g.getHex();
}

std::string PreparationCache::signSubject(const io::SubjectRef& ref) const {
    Signature s;
    s.add(m_common).add(ref.id).add(getFileSignature(ref.staticMb));
    for (const auto& k : ref.staticKinect) {
        s.add(getFileSignature(k));
    }
    return s.getHex();
}

std::string PreparationCache::signTrial(const std::string& subjectSignature, const io::TrialRef& t,
                                        const std::string& key, const io::Edits& edits) const {
    Signature s;
    s.add(subjectSignature).add(key).add(t.movement);
    s.add(static_cast<int64_t>(t.repetition)).add(getFileSignature(t.mb)).add(t.truth);
    for (const auto& k : t.kinect) {
        s.add(getFileSignature(k));
    }
    s.add(t.angles.empty() ? std::string() : getFileSignature(t.angles));
    if (const auto e = edits.events.find(key); e != edits.events.end()) {
        for (const auto& p : {e->second.mb, e->second.kinect1, e->second.kinect2}) {
            s.add(p ? p->startS : -1e300).add(p ? p->endS : -1e300);
        }
        s.add(e->second.source);
    }
    if (const auto c = edits.kinectChoice.find(key); c != edits.kinectChoice.end()) {
        s.add(c->second);
    }
    return s.getHex();
}

bool PreparationCache::readBytes(const std::string& path, std::string& bytes) {
    std::error_code ec;
    return std::filesystem::exists(path, ec) &&
           static_cast<bool>(util::readWholeFileInto(path, bytes));
}

std::string PreparationCache::getExtraPath(size_t i, const std::string& path) const {
    return m_options.extraCacheDirs[i] + "/" + std::filesystem::path(path).filename().string();
}

void PreparationCache::copyInto(const std::string& from, const std::string& to) {
    std::error_code ec;
    std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing, ec);
}

void PreparationCache::write(const std::string& path, const std::string& bytes) {
    if (auto st = util::writeFileAtomically(path, bytes, false); !st) {
        warn(path + ": not written (" + st.error().message + ")");
    }
}

void PreparationCache::warn(const std::string& w) {
    std::lock_guard lock(m_mutex);
    m_warnings.push_back(w);
}

void ReadAhead::advance(const std::vector<size_t>& group, size_t gi) const {
    if (gi + kAhead < group.size()) {
        util::adviseWillNeed(m_paths(group[gi + kAhead]));
    }
}

void ReadAhead::start(const std::vector<size_t>& group) const {
    for (size_t from : {size_t(0), group.size() / 2}) {
        for (size_t gi = from; gi < std::min(group.size(), from + kAhead); ++gi) {
            util::adviseWillNeed(m_paths(group[gi]));
        }
    }
}

} // namespace kinframe::pipeline::detail
