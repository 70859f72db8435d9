// Stream preparation (METHODS.md §7): each recording gap-filled, resampled to 100 Hz, filtered
// and, between the events, time-normalised (streams.h).

#include "streams.h"

#include "kinframe/io/skeleton.h"

#include "kinframe/io/recording.h"
#include "kinframe/model/marker_match.h"
#include "kinframe/signal/butterworth.h"
#include "kinframe/signal/gaps.h"
#include "kinframe/signal/spline.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace kinframe::pipeline {

namespace detail {

namespace {
constexpr double kRate = 100.0;
} // namespace

Error withContext(Error e, const std::string& file, const std::string& context) {
    if (e.file.empty()) {
        e.file = file;
    }
    e.message = context + (e.message.empty() ? "" : ": " + e.message);
    return e;
}

// The low-pass of `lanes` series of one length stored interleaved (sample i of series g at
// x[i · lanes + g]), in that layout, per the options (METHODS.md §7): the wavelet's computes the
// series side by side, each the bits it has alone; Butterworth's (residual analysis per series)
// takes them one by one. A lowered wavelet level is noted once.
Result<std::vector<double>> lowPassLanes(std::span<const double> x, size_t lanes,
                                         const WaveletFilter& wavelet, const ProcessingOptions& o,
                                         TrialQuality& q, const std::string& what) {
    if (o.filter == "butterworth") {
        const size_t n = x.size() / lanes;
        std::vector<double> out(x.size()), one(n);
        for (size_t g = 0; g < lanes; ++g) {
            for (size_t k = 0; k < n; ++k) {
                one[k] = x[k * lanes + g];
            }
            double cutoff = o.butterworthCutoffHz;
            if (!(cutoff > 0)) {
                auto ra = calcResidualAnalysis(one, kRate);
                if (!ra) {
                    return ra.error();
                }
                cutoff = ra->chosenHz;
            }
            auto f = filtfilt(makeButterworthLowPass(cutoff, kRate), one);
            if (!f) {
                return f.error();
            }
            for (size_t k = 0; k < n; ++k) {
                out[k * lanes + g] = (*f)[k];
            }
        }
        return out;
    }
    int clamped = 0;
    auto y = applyWaveletFilterInterleaved(x, lanes, wavelet, &clamped);
    if (y && clamped > 0) {
        const std::string w =
            "wavelet level lowered to " + std::to_string(clamped) + " (" + what + " is short)";
        if (q.notes.empty() || q.notes.back() != w) {
            q.notes.push_back(w);
        }
    }
    return y;
}

// Low-pass of one coordinate series per the options.
Result<std::vector<double>> lowPass(std::span<const double> x, const WaveletFilter& wavelet,
                                    const ProcessingOptions& o, TrialQuality& q,
                                    const std::string& what) {
    return lowPassLanes(x, 1, wavelet, o, q, what);
}

namespace {

// The uniform 100 Hz grid of a recording, from its first time to its last (QTM: exactly its
// frames), points per sample, every value NaN until filled.
UniformStream makeUniformStream(const io::Recording& rec, size_t points) {
    UniformStream out;
    out.t0 = rec.times.front();
    out.points = points;
    const double span = rec.times.back() - rec.times.front();
    out.samples = static_cast<size_t>(std::floor(span * kRate + 1e-6)) + 1;
    out.data.assign(out.samples * out.points, Vec3::Constant(NAN));
    return out;
}

// A point's three coordinates (interleaved x y z at the recording's times, gaps filled) on the
// grid, interleaved likewise: a not-a-knot spline through each coordinate.
Status resamplePoint(const io::Recording& rec, std::span<const double> xyz,
                     std::span<const double> grid, std::vector<double>& out,
                     const std::string& name) {
    const size_t n = rec.times.size();
    std::vector<double> col(n), colOut(grid.size());
    out.resize(3 * grid.size());
    for (size_t d = 0; d < 3; ++d) {
        for (size_t k = 0; k < n; ++k) {
            col[k] = xyz[3 * k + d];
        }
        auto s = CubicSpline::make(rec.times, col);
        if (!s) {
            return withContext(s.error(), rec.file, name);
        }
        s->evalSorted(grid, colOut);
        for (size_t k = 0; k < grid.size(); ++k) {
            out[3 * k + d] = colOut[k];
        }
    }
    return Ok{};
}

} // namespace

// A marker-based recording on the model's labels: gap-filled, filtered, derived points added.
Result<UniformStream> prepareMb(const io::Recording& rec, const BodyModel& model,
                                const std::map<std::string, std::string>& markerMap,
                                const ProcessingOptions& o, TrialQuality& q, bool allOptional,
                                std::vector<bool>& present) {
    const size_t n = rec.frameCount();
    const size_t labels = model.mbLabels.size();
    // Uniform 100 Hz is what QTM writes; other rates are resampled by the spline below.
    std::vector<int> column(static_cast<size_t>(model.measuredCount), -1);
    present.assign(column.size(), false);
    for (size_t i = 0; i < column.size(); ++i) {
        const std::string& label = model.mbLabels[i];
        const auto mapped = markerMap.find(label);
        const std::string want = mapped == markerMap.end() ? label : mapped->second;
        // The label itself, else the label behind a subject prefix; a marker mapped to "" has
        // no label (the lab does not have it).
        for (size_t c = 0; c < rec.labelCount() && !want.empty(); ++c) {
            if (rec.labels[c] == want) {
                column[i] = static_cast<int>(c);
                break;
            }
            if (column[i] < 0 && stripSubjectPrefix(rec.labels[c]) == want) {
                column[i] = static_cast<int>(c);
            }
        }
        present[i] = column[i] >= 0;
    }
    if (std::find(present.begin(), present.end(), true) == present.end() && !allOptional) {
        Error e;
        e.file = rec.file;
        e.expected = "some of the model's markers (a marker_map names a lab's labels)";
        e.found = "none among " + std::to_string(rec.labelCount()) + " labels";
        return e;
    }
    if (n < 10) {
        return makeError("only " + std::to_string(n) + " frames", rec.file);
    }
    UniformStream out = makeUniformStream(rec, labels);
    const bool onGrid = std::abs(rec.rateHz - kRate) < 1e-9 && out.samples == n;
    std::vector<double> xyz(3 * n), onGridXyz;
    std::vector<unsigned char> miss(n);
    const std::vector<double> grid = times(out);
    for (int i = 0; i < model.measuredCount; ++i) {
        const int c = column[static_cast<size_t>(i)];
        if (c < 0) {
            continue;
        }
        for (size_t k = 0; k < n; ++k) {
            const Vec3& p = rec.at(k, static_cast<size_t>(c));
            xyz[3 * k] = p.x();
            xyz[3 * k + 1] = p.y();
            xyz[3 * k + 2] = p.z();
            miss[k] = rec.isMissing(k, static_cast<size_t>(c));
        }
        const std::string& name = model.mbLabels[static_cast<size_t>(i)];
        // A label with fewer than two samples has no trajectory to fill: the marker is absent
        // (the segments that need it are n/a), as if the file did not have it.
        if (std::count(miss.begin(), miss.end(), 0) < 2) {
            present[static_cast<size_t>(i)] = false;
            q.warnings.push_back(rec.file + ": marker " + name + " has " +
                                 std::to_string(std::count(miss.begin(), miss.end(), 0)) +
                                 " valid samples of " + std::to_string(n) + ": absent");
            continue;
        }
        auto rep = fillPointGaps(rec.times, xyz, miss, name);
        if (!rep) {
            return withContext(rep.error(), rec.file, "gap filling");
        }
        q.mbSamplesFilled += rep->missing;
        for (const Gap& g : rep->longerThan(0.5)) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "%s: %.2f s gap at %.2f s", name.c_str(), g.durationS,
                          rec.times[g.first]);
            q.longGaps.emplace_back(buf);
        }
        // The point's three coordinates on the grid, interleaved as xyz is, filtered together.
        if (!onGrid) {
            if (auto st = resamplePoint(rec, xyz, grid, onGridXyz, name); !st) {
                return st.error();
            }
        }
        auto f = lowPassLanes(onGrid ? std::span<const double>(xyz) : onGridXyz, 3, o.mbWavelet, o,
                              q, "the marker recording");
        if (!f) {
            return withContext(f.error(), rec.file, "filtering " + name);
        }
        for (size_t k = 0; k < out.samples; ++k) {
            Vec3& p = out.data[k * labels + static_cast<size_t>(i)];
            p = Vec3((*f)[3 * k], (*f)[3 * k + 1], (*f)[3 * k + 2]);
        }
    }
    for (size_t k = 0; k < out.samples; ++k) {
        calcDerivedPoints(model, std::span<Vec3>(out.data).subspan(k * labels, labels));
    }
    return out;
}

// 6-DoF bodies: per body its origin and its rotation's three columns as four points, gap-filled,
// resampled to 100 Hz and filtered like markers; rotations are projected back onto SO(3) where
// they are used (getBodyRotation).
Result<UniformStream> prepareBodies(const io::Recording& rec, const ProcessingOptions& o,
                                    TrialQuality& q) {
    const size_t n = rec.frameCount();
    const size_t B = rec.labelCount();
    if (!rec.hasBodies()) {
        return makeError("expected 6-DoF bodies (a QTM 6D or Vicon target file)", rec.file);
    }
    if (n < 10) {
        return makeError("only " + std::to_string(n) + " frames", rec.file);
    }
    UniformStream out = makeUniformStream(rec, 4 * B);
    const std::vector<double> grid = times(out);
    std::vector<double> xyz(3 * n), onGridXyz, colOut(out.samples);
    std::vector<unsigned char> miss(n);
    for (size_t b = 0; b < B; ++b) {
        size_t present = 0;
        for (size_t k = 0; k < n; ++k) {
            miss[k] = rec.isMissing(k, b) || !rec.rotations[k * B + b].allFinite();
            present += miss[k] ? 0 : 1;
        }
        if (present < 2) {
            q.warnings.push_back(rec.file + ": body " + rec.labels[b] + " is never tracked");
            continue;
        }
        for (size_t v = 0; v < 4; ++v) {
            for (size_t k = 0; k < n; ++k) {
                const Vec3 p = v == 0
                                   ? rec.at(k, b)
                                   : Vec3(rec.rotations[k * B + b].col(static_cast<long>(v - 1)));
                for (size_t d = 0; d < 3; ++d) {
                    xyz[3 * k + d] = miss[k] ? NAN : p[static_cast<long>(d)];
                }
            }
            const std::string name = rec.labels[b] + (v == 0 ? "" : " rotation");
            auto rep = fillPointGaps(rec.times, xyz, miss, name);
            if (!rep) {
                return withContext(rep.error(), rec.file, "gap filling");
            }
            if (v == 0) {
                q.mbSamplesFilled += rep->missing;
            }
            if (auto st = resamplePoint(rec, xyz, grid, onGridXyz, name); !st) {
                return st.error();
            }
            for (size_t d = 0; d < 3; ++d) {
                for (size_t k = 0; k < out.samples; ++k) {
                    colOut[k] = onGridXyz[3 * k + d];
                }
                auto f = lowPass(colOut, o.mbWavelet, o, q, "the body recording");
                if (!f) {
                    return withContext(f.error(), rec.file, "filtering " + name);
                }
                for (size_t k = 0; k < out.samples; ++k) {
                    out.data[k * out.points + 4 * b + v][static_cast<long>(d)] = (*f)[k];
                }
            }
        }
    }
    return out;
}

// A Kinect recording: untracked joints as gaps, resampled to 100 Hz, filtered.
Result<UniformStream> prepareKinect(const io::Recording& rec, const ProcessingOptions& o,
                                    TrialQuality& q, int onlyJoint) {
    const size_t n = rec.frameCount();
    if (rec.labelCount() != 25) {
        return makeError("expected the 25 Kinect joints", rec.file);
    }
    if (n < 10) {
        return makeError("only " + std::to_string(n) + " body frames", rec.file);
    }
    // Positions, then (where the file has them) each joint's SDK rotation as three column
    // vectors: gap filling, resampling and filtering treat them as points, and KS projects the
    // result back onto SO(3) (calcKsFrame).
    const size_t P = rec.hasOrientations() ? kKinectWithOrientations : kKinectJoints;
    const size_t C = 3 * P;
    // Channel-major: every sample of channel 0 (joint 0's x), then of channel 1 …
    std::vector<double> values(n * C, NAN);
    std::vector<double> xyz(3 * n);
    std::vector<int> states(n);
    // A joint not wanted is checked and counted but not filled: its gaps hold 0 (finite, so
    // that the resampling's check sees what it would see after filling), then it stays NaN.
    auto wanted = [&](size_t j) { return onlyJoint < 0 || static_cast<size_t>(onlyJoint) == j; };
    auto fillOrScan = [&](size_t j, std::span<const unsigned char> miss,
                          const std::string& name) -> Result<GapReport> {
        if (wanted(j)) {
            return fillPointGaps(rec.times, xyz, miss, name);
        }
        auto rep = scanPointGaps(rec.times, xyz, miss, name);
        if (rep) {
            for (size_t k = 0; k < n; ++k) {
                if (miss[k]) {
                    xyz[3 * k] = xyz[3 * k + 1] = xyz[3 * k + 2] = 0.0;
                }
            }
        }
        return rep;
    };
    std::string absentJoints;
    for (size_t j = 0; j < 25; ++j) {
        for (size_t k = 0; k < n; ++k) {
            const Vec3& p = rec.at(k, j);
            xyz[3 * k] = p.x();
            xyz[3 * k + 1] = p.y();
            xyz[3 * k + 2] = p.z();
            states[k] = rec.states.empty() ? (rec.isMissing(k, j) ? 0 : 2) : rec.states[k * 25 + j];
        }
        size_t inferred = 0;
        const auto mask = makeKinectMissingMask(xyz, states, &inferred);
        q.kinectInferred += inferred;
        // A joint with fewer than two tracked samples (never tracked, or not in the file's
        // skeleton: UI-PRMD has no hands) is absent: NaN, and so are the segments that use it.
        if (std::count(mask.begin(), mask.end(), 0) < 2) {
            absentJoints += (absentJoints.empty() ? "" : ", ") + rec.labels[j];
            continue;
        }
        auto rep = fillOrScan(j, mask, rec.labels[j]);
        if (!rep) {
            return withContext(rep.error(), rec.file, "gap filling");
        }
        q.kinectSamplesFilled += rep->missing;
        for (size_t d = 0; d < 3; ++d) {
            for (size_t k = 0; k < n; ++k) {
                values[(3 * j + d) * n + k] = xyz[3 * k + d];
            }
        }
        if (P == kKinectJoints) {
            continue;
        }
        // The orientation's columns, missing where the quaternion is (leaf joints: always).
        std::vector<unsigned char> qMissing(n, 0);
        size_t present = 0;
        for (size_t k = 0; k < n; ++k) {
            const Eigen::Vector4d& o = rec.orientations[k * 25 + j];
            qMissing[k] = o.allFinite() && states[k] != 0 ? 0 : 1;
            present += qMissing[k] ? 0 : 1;
        }
        if (present < 2) {
            continue; // a leaf joint, or never tracked: stays NaN
        }
        if (!wanted(j)) {
            // The matrix of a finite quaternion is finite (a Recording's orientations are unit
            // quaternions or NaN), so the columns are checked as zeros: the gaps' checks once
            // (the three columns share them), the resampling's on zeros.
            std::fill(xyz.begin(), xyz.end(), 0.0);
            auto orep = scanPointGaps(rec.times, xyz, qMissing, rec.labels[j] + " orientation");
            if (!orep) {
                return withContext(orep.error(), rec.file, "gap filling");
            }
            std::fill_n(values.begin() + static_cast<long>(3 * (kKinectJoints + 3 * j) * n), 9 * n,
                        0.0);
            continue;
        }
        std::vector<double> cols(9 * n);
        for (size_t k = 0; k < n; ++k) {
            const Eigen::Vector4d& o = rec.orientations[k * 25 + j];
            const Mat3 R = qMissing[k] ? makeNanMatrix()
                                       : Mat3(Eigen::Quaterniond(o[0], o[1], o[2], o[3])
                                                  .normalized()
                                                  .toRotationMatrix());
            for (size_t c = 0; c < 9; ++c) {
                cols[9 * k + c] = R(static_cast<long>(c % 3), static_cast<long>(c / 3));
            }
        }
        for (size_t c = 0; c < 3; ++c) {
            for (size_t k = 0; k < n; ++k) {
                for (size_t d = 0; d < 3; ++d) {
                    xyz[3 * k + d] = cols[9 * k + 3 * c + d];
                }
            }
            auto orep = fillOrScan(j, qMissing, rec.labels[j] + " orientation");
            if (!orep) {
                return withContext(orep.error(), rec.file, "gap filling");
            }
            for (size_t d = 0; d < 3; ++d) {
                for (size_t k = 0; k < n; ++k) {
                    values[(3 * (kKinectJoints + 3 * j + c) + d) * n + k] = xyz[3 * k + d];
                }
            }
        }
    }
    if (!absentJoints.empty()) {
        q.notes.push_back(rec.file + ": tracked in fewer than 2 frames, absent: " + absentJoints);
    }
    // Orientations a joint does not have (leaf joints) are absent columns: not resampled, NaN.
    // Channels of joints not wanted are checked only.
    std::vector<unsigned char> absent(C, kResampleChannel);
    auto jointOf = [](size_t c) {
        return c < 3 * kKinectJoints ? c / 3 : (c / 3 - kKinectJoints) / 3;
    };
    for (size_t c = 0; c < C; ++c) {
        absent[c] = !std::isfinite(values[c * n]) ? kSkipChannel
                    : wanted(jointOf(c))          ? kResampleChannel
                                                  : kCheckChannel;
    }
    auto rs = resampleUniform(rec.times, values, C, kRate, rec.firstDataLine, rec.file,
                              ChannelLayout::ChannelMajor, absent);
    if (!rs) {
        return rs.error();
    }
    q.kinectDuplicates += rs->duplicatesDropped;
    UniformStream out;
    out.t0 = rs->t0;
    out.samples = rs->samples;
    out.points = P;
    out.data.assign(out.samples * P, Vec3::Constant(NAN));
    // Positions: a joint's three coordinates interleaved and low-passed together.
    std::vector<double> xyzOut(3 * out.samples);
    for (size_t j = 0; j < kKinectJoints; ++j) {
        // The coordinates to filter, in their order: all three of a wanted joint, except one
        // whose first value is not finite (left unfiltered and NaN, as before).
        std::vector<size_t> dims;
        for (size_t d = 0; d < 3; ++d) {
            if (absent[3 * j + d] == kResampleChannel) {
                dims.push_back(d);
            }
        }
        if (dims.empty()) {
            continue; // a joint not wanted: NaN
        }
        const size_t lanes = dims.size();
        for (size_t g = 0; g < lanes; ++g) {
            const double* v = rs->values.data() + (3 * j + dims[g]) * out.samples;
            for (size_t k = 0; k < out.samples; ++k) {
                xyzOut[lanes * k + g] = v[k];
            }
        }
        auto f = lowPassLanes(std::span<const double>(xyzOut).first(lanes * out.samples), lanes,
                              o.kinectWavelet, o, q, "the Kinect recording");
        if (!f) {
            return withContext(f.error(), rec.file, "filtering");
        }
        for (size_t k = 0; k < out.samples; ++k) {
            for (size_t g = 0; g < lanes; ++g) {
                out.data[k * P + j][static_cast<long>(dims[g])] = (*f)[lanes * k + g];
            }
        }
    }
    // Orientations are not low-passed: the SDK smooths them itself, and its arm and wrist frames
    // flip their twist between frames (README "A real recording"), which a low-pass would blend
    // into matrices that are no rotation.
    for (size_t c = 3 * kKinectJoints; c < C; ++c) {
        if (absent[c] != kResampleChannel) {
            continue; // an orientation the joint does not have, or a joint not wanted: NaN
        }
        const double* v = rs->values.data() + c * out.samples;
        for (size_t k = 0; k < out.samples; ++k) {
            out.data[k * P + c / 3][static_cast<long>(c % 3)] = v[k];
        }
    }
    return out;
}

// Reads and prepares one Kinect recording; bytes counts the input read.
void applySessionRate(io::Recording& rec, const io::Session& session, const std::string& device,
                      TrialQuality& q) {
    const auto it = session.ratesHz.find(device);
    if (!rec.nominalTimes) {
        return;
    }
    if (it == session.ratesHz.end()) {
        // Nothing sets the rate but the format's nominal one: worth checking.
        rec.warnings.insert(rec.warnings.begin(), io::describeNominalTimes(rec));
        return;
    }
    if (it->second == rec.rateHz) {
        return;
    }
    rec.setNominalRate(it->second);
    q.warnings.push_back(rec.file + ": no time column; " + std::to_string(it->second) +
                         " Hz from the session's rates_hz");
}

Result<UniformStream> loadKinect(const std::string& path, const io::Session& session,
                                 const ProcessingOptions& o, TrialQuality& q, double& bytes,
                                 int onlyJoint, io::Recording* keep) {
    auto rec = io::readRecording(path);
    if (!rec) {
        return rec.error();
    }
    bytes += static_cast<double>(std::filesystem::file_size(path));
    if (auto st = io::convertToKinectV2(*rec, session.tracker); !st) {
        return st.error();
    }
    for (const std::string& note : rec->trackerNotes) {
        q.notes.push_back(rec->file + ": " + note);
    }
    applySessionRate(*rec, session, "kinect", q);
    auto out = prepareKinect(*rec, o, q, onlyJoint);
    if (out && keep != nullptr) {
        *keep = std::move(*rec);
    }
    return out;
}

std::vector<double> times(const UniformStream& s) {
    std::vector<double> t(s.samples);
    for (size_t k = 0; k < s.samples; ++k) {
        t[k] = s.timeAt(k);
    }
    return t;
}

// Points of a stream at the 101 normalised times of the events.
Result<std::vector<Vec3>> normalise(const UniformStream& s, const EventPair& ev, size_t firstPoint,
                                    size_t count, const std::string& file) {
    auto plan = TimeNormalisation::make(times(s), ev);
    if (!plan) {
        Error e = plan.error();
        e.file = file;
        return e;
    }
    // The points' coordinates are the stream's rows side by side (series 3j + d of sample k at
    // row k), read where they are and written straight into the points' 101 rows.
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "a Vec3 is three packed doubles");
    std::vector<Vec3> out(101 * count);
    if (count > 0) {
        plan->evaluateInterleaved(s.data.data()->data() + 3 * firstPoint, 3 * s.points, 3 * count,
                                  out.data()->data());
    }
    return out;
}

// The part of a trajectory between the events.
std::vector<Vec3> crop(const std::vector<Vec3>& traj, const UniformStream& s, const EventPair& ev) {
    std::vector<Vec3> out;
    for (size_t k = 0; k < s.samples; ++k) {
        const double t = s.timeAt(k);
        if (t >= ev.startS - 1e-9 && t <= ev.endS + 1e-9) {
            out.push_back(traj[k]);
        }
    }
    return out;
}

} // namespace detail

std::vector<Vec3> getPointTrajectory(const UniformStream& s, size_t point) {
    std::vector<Vec3> t(s.samples);
    for (size_t k = 0; k < s.samples; ++k) {
        t[k] = s.data[k * s.points + point];
    }
    return t;
}

std::vector<Vec3> calcCentroidTrajectory(const UniformStream& s, const ClusterDef& c) {
    std::vector<Vec3> t(s.samples, Vec3::Zero());
    for (size_t k = 0; k < s.samples; ++k) {
        for (int m : c.markers) {
            t[k] += s.data[k * s.points + static_cast<size_t>(m)];
        }
        t[k] /= static_cast<double>(c.markers.size());
    }
    return t;
}

} // namespace kinframe::pipeline
