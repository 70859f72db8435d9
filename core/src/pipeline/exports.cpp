#include "kinframe/pipeline/exports.h"

#include "kinframe/util/files.h"
#include "kinframe/version.h"

#include <nlohmann/json.hpp>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace kinframe::pipeline {

namespace {

std::string num(double v, int decimals = 6) {
    if (!std::isfinite(v)) {
        return "";
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

const char* axisName(int a) {
    return kAxisNames[a];
}

} // namespace

std::string formatMeanSd(const Summary& s, int decimals) {
    if (s.n == 0 || !std::isfinite(s.mean)) {
        return "n/a";
    }
    char buf[64];
    if (std::isfinite(s.sd)) {
        std::snprintf(buf, sizeof buf, "%.*f ± %.*f", decimals, s.mean, decimals, s.sd);
    } else {
        std::snprintf(buf, sizeof buf, "%.*f", decimals, s.mean);
    }
    return buf;
}

namespace {
std::string formatAgreementCsvOf(const SessionData& d, const CohortTables& tables) {
    auto v = [](double x) { return num(x); }; // a value not computed is an empty field
    std::string out = "movement,joint,method,axis,n,bias,sd_diff,loa_low,loa_high,rom_bias,"
                      "rom_sd_diff,rom_loa_low,rom_loa_high,rom_bias_ci_low,rom_bias_ci_high,"
                      "rom_loa_low_ci_low,rom_loa_low_ci_high,rom_loa_high_ci_low,"
                      "rom_loa_high_ci_high,icc21,icc21_ci_low,icc21_ci_high,icc31,icc31_ci_low,"
                      "icc31_ci_high\n";
    for (const StatRow& s : tables.stats) {
        const BlandAltman& p = s.pooled;
        const BlandAltman& r = s.rom;
        const IccPair& i = s.romIcc;
        const double values[] = {
            p.bias,        p.sd,           p.loaLow,       p.loaHigh,       r.bias,
            r.sd,          r.loaLow,       r.loaHigh,      r.biasCiLow,     r.biasCiHigh,
            r.loaLowCiLow, r.loaLowCiHigh, r.loaHighCiLow, r.loaHighCiHigh, i.icc21.value,
            i.icc21.ciLow, i.icc21.ciHigh, i.icc31.value,  i.icc31.ciLow,   i.icc31.ciHigh};
        out += d.movements[static_cast<size_t>(s.movement)].id + "," +
               d.model.joints[static_cast<size_t>(s.joint)].name + "," + s.method + "," +
               axisName(s.axis) + "," + std::to_string(r.n);
        for (double x : values) {
            out += ',';
            out += v(x);
        }
        out += "\n";
    }
    return out;
}
} // namespace

std::string formatAgreementCsv(const Analysis& a) {
    return formatAgreementCsvOf(a.getData(), a.getTables());
}

namespace {
constexpr int kNormalisedSamples = 101; // 0…100 % of the movement
} // namespace

namespace {
std::string formatSpmCsvOf(const SessionData& d, const CohortTables& tables) {
    auto v = [](double x) { return num(x); }; // a value not computed is an empty field
    std::string out = "movement,joint,method,axis,n,fwhm,threshold,percent,t\n";
    for (const StatRow& s : tables.stats) {
        const std::string prefix = d.movements[static_cast<size_t>(s.movement)].id + "," +
                                   d.model.joints[static_cast<size_t>(s.joint)].name + "," +
                                   s.method + "," + axisName(s.axis) + "," +
                                   std::to_string(s.spm.n) + "," + v(s.spm.fwhm) + "," +
                                   v(s.spm.threshold) + ",";
        for (int p = 0; p < kNormalisedSamples; ++p) {
            const double t = static_cast<size_t>(p) < s.spm.t.size()
                                 ? s.spm.t[static_cast<size_t>(p)]
                                 : std::numeric_limits<double>::quiet_NaN();
            out += prefix + std::to_string(p) + "," + v(t) + "\n";
        }
    }
    return out;
}
} // namespace

std::string formatSpmCsv(const Analysis& a) {
    return formatSpmCsvOf(a.getData(), a.getTables());
}

namespace {
std::string formatSpmClustersCsvOf(const SessionData& d, const CohortTables& tables) {
    // Nodes are percent: the curves are normalised to 101 samples, 0…100 %.
    const double step = 100.0 / (kNormalisedSamples - 1);
    std::string out = "movement,joint,method,axis,start_percent,end_percent,p\n";
    for (const StatRow& s : tables.stats) {
        for (const SpmCluster& c : s.spm.clusters) {
            out += d.movements[static_cast<size_t>(s.movement)].id + "," +
                   d.model.joints[static_cast<size_t>(s.joint)].name + "," + s.method + "," +
                   axisName(s.axis) + "," + num(c.start * step) + "," + num(c.end * step) + "," +
                   num(c.p) + "\n";
        }
    }
    return out;
}
} // namespace

std::string formatSpmClustersCsv(const Analysis& a) {
    return formatSpmClustersCsvOf(a.getData(), a.getTables());
}

namespace {
std::string formatStatsCsvOf(const SessionData& d, const CohortTables& tables) {
    std::string out = "movement,joint,method,axis,r_mean,r_sd,rmse_mean,rmse_sd,n,n_na,outliers,"
                      "geo_mean,geo_sd,jump_trials,impossible\n";
    for (const StatRow& s : tables.stats) {
        std::string outl;
        for (const auto& o : s.outliers) {
            outl += (outl.empty() ? "" : " ") + o;
        }
        out += d.movements[static_cast<size_t>(s.movement)].id + "," +
               d.model.joints[static_cast<size_t>(s.joint)].name + "," + s.method + "," +
               axisName(s.axis) + "," + num(s.r.mean) + "," + num(s.r.sd) + "," + num(s.rmse.mean) +
               "," + num(s.rmse.sd) + "," + std::to_string(s.r.n) + "," +
               std::to_string(s.r.excluded) + "," + outl + "," + num(s.geo.mean) + "," +
               num(s.geo.sd) + "," + std::to_string(s.jumpTrials) + "," +
               std::to_string(s.impossible) + "\n";
    }
    return out;
}
} // namespace

std::string formatStatsCsv(const Analysis& a) {
    return formatStatsCsvOf(a.getData(), a.getTables());
}

std::string formatTrialStorage(const Analysis& a, size_t trial) {
    const SessionData& d = a.getData();
    const PreparedTrial& t = d.trials[trial];
    const BodyModel& model = d.model;
    static const char* const kAxes[3] = {"xi", "zeta", "eta"};
    std::vector<std::string> names;
    std::vector<std::vector<double>> columns;
    std::vector<std::string> leftOut;
    auto add = [&](const std::string& name, const double* v) {
        std::vector<double> c(v, v + 101);
        if (std::all_of(c.begin(), c.end(), [](double x) { return std::isfinite(x); })) {
            names.push_back(name);
            columns.push_back(std::move(c));
        } else {
            leftOut.push_back(name);
        }
    };
    const auto mb = a.getMbAngles(trial);
    for (const std::string& jn : d.movements[static_cast<size_t>(t.movementIndex)].joints) {
        const auto joint = model.findJoint(jn);
        if (!joint) {
            continue;
        }
        const size_t j = static_cast<size_t>(*joint);
        for (size_t ax = 0; ax < 3; ++ax) {
            const std::string base = jn + "_" + kAxes[ax] + "_";
            add(base + "mb", mb.data() + (j * 3 + ax) * 101);
            for (const std::string& row : kMethodRows) {
                if (!isRowComputed(a.getSettings(), row)) {
                    continue;
                }
                add(base + row, a.getJointSeries(trial, row, j)->data() + ax * 101);
            }
        }
    }
    std::string out = t.key +
                      "\nversion=1\nnRows=101\nnColumns=" + std::to_string(names.size() + 1) +
                      "\ninDegrees=yes\n"
                      "KinFrame joint angles of one trial: time over its marker-based events "
                      "(101 normalised samples), degrees, per joint, axis and system (mb, the "
                      "Kinect methods, selected).\n";
    if (!leftOut.empty()) {
        out += "Left out (n/a samples):";
        for (const auto& n : leftOut) {
            out += " " + n;
        }
        out += "\n";
    }
    out += "endheader\ntime";
    for (const auto& n : names) {
        out += "\t" + n;
    }
    out += "\n";
    char buf[64];
    for (size_t p = 0; p < 101; ++p) {
        const double time = t.mbEvents.startS +
                            static_cast<double>(p) / 100.0 * (t.mbEvents.endS - t.mbEvents.startS);
        std::snprintf(buf, sizeof buf, "%.6f", time);
        out += buf;
        for (const auto& c : columns) {
            std::snprintf(buf, sizeof buf, "\t%.6f", c[p]);
            out += buf;
        }
        out += "\n";
    }
    return out;
}

Status writeExports(const Analysis& a, const std::string& outDir) {
    const ExportSource source{
        a.getData(),
        a.getTables(),
        a.getSettings(),
        [&a](size_t trial, int row, size_t joint) {
            return row < 0 ? a.getMbAngles(trial).data() + joint * 3 * 101
                           : a.getJointSeries(trial, kMethodRows[static_cast<size_t>(row)], joint)
                                 ->data(); // kept by the analysis's cache
        },
        [&a](size_t trial, int row, size_t joint) {
            return a.countImpossible(trial, kMethodRows[static_cast<size_t>(row)], joint);
        },
        [&a](size_t trial) { return a.getKinectQuality(trial); },
        [&a](size_t trial) { return a.getMbGimbalCount(trial); }};
    return writeExports(source, outDir);
}

Status writeExports(const ExportSource& src, const std::string& outDir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (ec) {
        return makeError("cannot create the folder: " + ec.message(), outDir);
    }
    const SessionData& d = src.data;
    const BodyModel& model = d.model;
    const auto& tables = src.tables;

    // curves.csv: every joint each trial's movement analyses, MB and every method row; millions of
    // rows, formatted in chunks of trials on every core (the prefix built once per curve, the
    // numbers written with to_chars) and written in order as they come, never whole in memory.
    auto curvesFile = util::AtomicFileWriter::open((fs::path(outDir) / "curves.csv").string());
    if (!curvesFile) {
        return curvesFile.error();
    }
    Status curvesWritten =
        curvesFile->append("subject,movement,repetition,joint,system,method,axis,percent,"
                           "angle_deg\n");
    auto formatCurves = [&](size_t first, size_t last) {
        std::string out;
        out.reserve((last - first) * kMethodRows.size() * 3 * 101 * 64);
        char line[64];
        for (size_t ti = first; ti < last; ++ti) {
            const PreparedTrial& t = d.trials[ti];
            // Every joint the trial's movement analyses, in the movement's order.
            for (const std::string& name :
                 d.movements[static_cast<size_t>(t.movementIndex)].joints) {
                const auto joint = model.findJoint(name);
                if (!joint) {
                    continue;
                }
                const std::string& jn = model.joints[static_cast<size_t>(*joint)].name;
                // The joint's three angles, index axis·101 + p.
                auto emit = [&](const double* ang, const char* system, const std::string& method) {
                    for (int ax = 0; ax < 3; ++ax) {
                        const std::string prefix = t.subject + "," + t.movement + "," +
                                                   std::to_string(t.repetition) + "," + jn + "," +
                                                   system + "," + method + "," + axisName(ax) + ",";
                        for (size_t p = 0; p < 101; ++p) {
                            const double v = ang[static_cast<size_t>(ax) * 101 + p];
                            out += prefix;
                            char* end = std::to_chars(line, line + 16, p).ptr;
                            *end++ = ',';
                            if (std::isfinite(v)) {
                                end = std::to_chars(end, line + sizeof line - 1, v,
                                                    std::chars_format::fixed, 4)
                                          .ptr;
                            }
                            *end++ = '\n';
                            out.append(line, static_cast<size_t>(end - line));
                        }
                    }
                };
                emit(src.jointAngles(ti, -1, static_cast<size_t>(*joint)), "mb", "");
                for (size_t r = 0; r < kMethodRows.size(); ++r) {
                    if ((kMethodRows[r] == "IK" && t.ikAngles.empty()) ||
                        !isRowComputed(src.settings, kMethodRows[r])) {
                        continue; // no angles file or no model: the row is empty, not written
                    }
                    emit(src.jointAngles(ti, static_cast<int>(r), static_cast<size_t>(*joint)),
                         "kinect", kMethodRows[r]);
                }
            }
        }
        return out;
    };
    // Chunks are disjoint sets of trials, and each trial's series live in its own part of the
    // analysis's cache (as when the analysis fills it, one trial per task), so the formatting
    // tasks share nothing they write.
    constexpr size_t kTrialsPerChunk = 16;
    size_t nextTrial = 0;
    tbb::parallel_pipeline(
        static_cast<size_t>(2 * tbb::this_task_arena::max_concurrency()),
        tbb::make_filter<void, std::pair<size_t, size_t>>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) {
                if (nextTrial >= d.trials.size() || !curvesWritten) {
                    fc.stop();
                    return std::pair<size_t, size_t>{};
                }
                const size_t first = nextTrial;
                nextTrial = std::min(d.trials.size(), first + kTrialsPerChunk);
                return std::pair{first, nextTrial};
            }) &
            tbb::make_filter<std::pair<size_t, size_t>, std::string>(
                tbb::filter_mode::parallel,
                [&](std::pair<size_t, size_t> range) {
                    return formatCurves(range.first, range.second);
                }) &
            tbb::make_filter<std::string, void>(tbb::filter_mode::serial_in_order,
                                                [&](const std::string& chunk) {
                                                    if (curvesWritten) {
                                                        curvesWritten = curvesFile->append(chunk);
                                                    }
                                                }));
    if (!curvesWritten) {
        return curvesWritten;
    }
    // Exports are written whole or not at all (a temporary file renamed over the old one), but
    // not fsynced: they are derived files that `process` writes again, and the sync of a 235 MB
    // curves.csv was a third of the cohort's export time.
    if (auto r = curvesFile->commit(false); !r) {
        return r;
    }
    char buf[512];
    // cohort.csv
    std::string cohort = "movement,joint,system,method,axis,percent,mean_deg,sd_deg,n\n";
    for (const CohortCurveRow& c : tables.curves) {
        for (size_t p = 0; p < c.curve.mean.size(); ++p) {
            std::snprintf(buf, sizeof buf, "%s,%s,%s,%s,%s,%zu,%s,%s,%d\n",
                          d.movements[static_cast<size_t>(c.movement)].id.c_str(),
                          model.joints[static_cast<size_t>(c.joint)].name.c_str(), c.system.c_str(),
                          c.method.c_str(), axisName(c.axis), p, num(c.curve.mean[p], 4).c_str(),
                          num(c.curve.sd[p], 4).c_str(), c.curve.n);
            cohort += buf;
        }
    }
    // ranking.csv
    std::string ranking = "segment,joint,movement,method,r_mean,rmse_mean,geo_mean,rank_r,"
                          "rank_rmse,rank_geo,rank,score_deg,bootstrap_wins,recommended,note\n";
    auto rank = [](int r) { return r > 0 ? std::to_string(r) : std::string(); };
    for (const RankingRow& r : tables.ranking) {
        ranking += r.segment + "," + r.joint + "," + r.movement + "," + r.method + "," +
                   num(r.meanR) + "," + num(r.meanRmse) + "," + num(r.meanGeo) + "," +
                   rank(r.rankR) + "," + rank(r.rankRmse) + "," + rank(r.rankGeo) + "," +
                   rank(r.rank) + "," + num(r.score) + "," + num(r.bootstrapWins, 3) + "," +
                   (r.recommended ? "yes" : "") + ",\"" + r.note + "\"\n";
    }
    // quality.csv
    std::string quality =
        "subject,movement,repetition,mb_samples_filled,kinect_samples_filled,kinect_inferred,"
        "long_gaps,ill_conditioned_frames,invalid_frames,branch_switches,gimbal_samples,kinect_"
        "chosen,"
        "kinect_correlation,choice_overridden,events,excluded,kinect_lag_s,reference,warnings,"
        "unavailable_segments,angle_jumps,sync_r,twist_repairs,registration_rms_mm,"
        "align_samples_skipped,pw_switches,impossible_samples,notes\n";
    nlohmann::json trialsJson = nlohmann::json::array();
    for (size_t ti = 0; ti < d.trials.size(); ++ti) {
        const PreparedTrial& t = d.trials[ti];
        const FrameQuality fq = src.kinectQuality(ti);
        int mbIll = 0;
        for (unsigned f : t.mbFlags) {
            mbIll += (f & kFlagIllConditioned) ? 1 : 0;
        }
        const double corr = t.kinectCorrelation.empty()
                                ? NAN
                                : t.kinectCorrelation[static_cast<size_t>(t.chosenKinect)];
        std::string warnings, notes;
        for (const auto& w : t.quality.warnings) {
            warnings += (warnings.empty() ? "" : "; ") + w;
        }
        for (const auto& n : t.quality.notes) {
            notes += (notes.empty() ? "" : "; ") + n;
        }
        std::snprintf(
            buf, sizeof buf, "%s,%s,%d,%zu,%zu,%zu,%zu,%d,%d,%d,%d,kinect%d,%s,%s,%s,%s,%s,%s,\"",
            t.subject.c_str(), t.movement.c_str(), t.repetition, t.quality.mbSamplesFilled,
            t.quality.kinectSamplesFilled, t.quality.kinectInferred, t.quality.longGaps.size(),
            fq.illConditioned + mbIll, fq.invalid, fq.branchSwitches, src.mbGimbalCount(ti),
            t.chosenKinect + 1, num(corr, 4).c_str(), t.choiceOverridden ? "yes" : "no",
            t.eventsAuto ? "auto" : "manual", t.excluded ? "yes" : "no",
            num(t.kinectLagS, 4).c_str(), t.reference.c_str());
        // Segments without their markers: "R_leg: no RANKM; L_leg: no LANKM".
        nlohmann::json unavailableJson = nlohmann::json::object();
        for (size_t s = 0; s < t.unavailable.size() && s < d.model.segments.size(); ++s) {
            if (!t.unavailable[s].empty()) {
                unavailableJson[d.model.segments[s].name] = t.unavailable[s];
            }
        }
        // Samples of the selected methods' angles (analysed joints × axes × 101) outside the
        // joints' limits (for PW and LM, the samples their clamp moved).
        int impossible = 0;
        const size_t selectedRow = kMethodRows.size() - 1;
        for (const std::string& name : d.movements[static_cast<size_t>(t.movementIndex)].joints) {
            if (const auto joint = model.findJoint(name)) {
                impossible += src.impossibleSamples(ti, static_cast<int>(selectedRow),
                                                    static_cast<size_t>(*joint));
            }
        }
        // Curves (method row × analysed joint × axis) of the trial with an angle jump.
        int jumps = 0;
        for (const std::string& name : d.movements[static_cast<size_t>(t.movementIndex)].joints) {
            const auto joint = model.findJoint(name);
            for (size_t r = 0; joint && r < kMethodRows.size(); ++r) {
                const double* a = src.jointAngles(ti, static_cast<int>(r), *joint);
                for (size_t k = 0; k < 3; ++k) {
                    jumps += hasAngleJump(std::span<const double>(a + k * 101, 101)) ? 1 : 0;
                }
            }
        }
        quality += buf + warnings + "\",\"" + describeUnavailableSegments(d.model, t) + "\"," +
                   std::to_string(jumps) + "," + num(t.syncR, 4) + "," +
                   std::to_string(fq.twistRepairs) + "," + num(t.registrationRmsMm, 1) + "," +
                   std::to_string(t.alignSamplesSkipped) + "," + std::to_string(fq.methodSwitches) +
                   "," + std::to_string(impossible) + ",\"" + notes + "\"\n";
        nlohmann::json tj;
        tj["key"] = t.key;
        tj["events"] = {{"mb", {t.mbEvents.startS, t.mbEvents.endS}},
                        {"source", t.eventsAuto ? "auto" : "manual"}};
        for (size_t k = 0; k < t.kinectEvents.size(); ++k) {
            tj["events"]["kinect" + std::to_string(k + 1)] = {t.kinectEvents[k].startS,
                                                              t.kinectEvents[k].endS};
        }
        tj["kinect_chosen"] = "kinect" + std::to_string(t.chosenKinect + 1);
        tj["kinect_lag_s"] = t.kinectLagS;
        tj["lag_refined"] = t.lagRefined;
        tj["sync_r"] = std::isfinite(t.syncR) ? nlohmann::json(t.syncR) : nlohmann::json(nullptr);
        tj["sync_ok"] = std::isfinite(t.syncR) && t.syncR >= kSyncThreshold;
        tj["reference"] = t.reference;
        tj["kinect_correlation"] = t.kinectCorrelation;
        tj["long_gaps"] = t.quality.longGaps;
        tj["warnings"] = t.quality.warnings;
        tj["notes"] = t.quality.notes;
        tj["angle_jumps"] = jumps;
        tj["twist_repairs"] = fq.twistRepairs;
        tj["pw_switches"] = fq.methodSwitches;
        tj["impossible_samples"] = impossible;
        tj["registration_rms_mm"] = std::isfinite(t.registrationRmsMm)
                                        ? nlohmann::json(t.registrationRmsMm)
                                        : nlohmann::json(nullptr);
        tj["anchor"] = t.anchor;
        tj["align_samples_skipped"] = t.alignSamplesSkipped;
        tj["unavailable_segments"] = unavailableJson;
        trialsJson.push_back(tj);
    }
    // summary.json
    nlohmann::json s;
    s["kinframe_version"] = kVersion;
    s["session"] = d.session.name;
    s["reference_anchor"] = d.session.referenceAnchor;
    s["segmented"] = d.session.segmented;
    s["model"] = model.name;
    const AnalysisSettings& st = src.settings;
    nlohmann::json methods = nlohmann::json::object();
    for (size_t i = 0; i < model.segments.size(); ++i) {
        methods[model.segments[i].name] = {
            {"method", std::string(toString(st.selected[i].method))},
            {"align", std::string(toString(st.selected[i].align))},
            {"branch", std::string(toString(st.selected[i].branch))}};
    }
    s["settings"] = {
        // The keys of kinframe.json's settings (the run's values: the file's, or the flags').
        {"filter", d.options.filter},
        {"wavelet", d.options.mbWavelet.wavelet},
        {"mb_level", d.options.mbWavelet.level},
        {"kinect_level", d.options.kinectWavelet.level},
        {"butterworth_cutoff_hz", d.options.butterworthCutoffHz > 0
                                      ? nlohmann::json(d.options.butterworthCutoffHz)
                                      : nlohmann::json("auto")},
        {"cluster_fit", d.options.clusterFit == ClusterFit::Svd ? "svd" : "basis3"},
        {"euler", st.euler.name()},
        {"band", st.band == BandMode::Thesis ? "thesis" : "between"},
        {"exclude_outliers", st.excludeOutliers},
        {"ks_twist_repair", st.ksTwistRepair},
        {"methods", methods}};
    s["recommendation"] = tables.recommendation;
    s["trials"] = trialsJson;
    nlohmann::json statsJson = nlohmann::json::array();
    for (const StatRow& r : tables.stats) {
        auto val = [](double v) {
            return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
        };
        statsJson.push_back({{"movement", d.movements[static_cast<size_t>(r.movement)].id},
                             {"joint", model.joints[static_cast<size_t>(r.joint)].name},
                             {"method", r.method},
                             {"axis", axisName(r.axis)},
                             {"r_mean", val(r.r.mean)},
                             {"r_sd", val(r.r.sd)},
                             {"rmse_mean", val(r.rmse.mean)},
                             {"rmse_sd", val(r.rmse.sd)},
                             {"n", r.r.n},
                             {"n_na", r.r.excluded},
                             {"outliers", r.outliers},
                             {"jump_trials", r.jumpTrials},
                             {"impossible", r.impossible},
                             {"geo_mean", val(r.geo.mean)},
                             {"geo_sd", val(r.geo.sd)}});
    }
    s["stats"] = statsJson;
    nlohmann::json failures = nlohmann::json::array();
    for (const auto& f : d.failures) {
        failures.push_back({{"trial", f.key}, {"error", f.error.str()}});
    }
    s["failures"] = failures;

    const std::string stats = formatStatsCsvOf(d, tables),
                      agreement = formatAgreementCsvOf(d, tables), spm = formatSpmCsvOf(d, tables),
                      spmClusters = formatSpmClustersCsvOf(d, tables);
    const std::pair<const char*, const std::string*> files[] = {
        {"cohort.csv", &cohort},           {"ranking.csv", &ranking},
        {"quality.csv", &quality},         {"stats.csv", &stats},
        {"agreement.csv", &agreement},     {"spm.csv", &spm},
        {"spm_clusters.csv", &spmClusters}};
    for (const auto& [name, text] : files) {
        if (auto r = util::writeFileAtomically((fs::path(outDir) / name).string(), *text, false);
            !r) {
            return r;
        }
    }
    return util::writeFileAtomically((fs::path(outDir) / "summary.json").string(), s.dump(1) + "\n",
                                     false);
}

Result<io::Recording> makeTrialRecording(const SessionData& d, size_t trial) {
    if (trial >= d.trials.size()) {
        return makeError("no trial " + std::to_string(trial));
    }
    const PreparedTrial& t = d.trials[trial];
    const UniformStream& mb = t.mbFull;
    if (mb.samples == 0 || mb.points == 0) {
        return makeError(t.key + ": no full-rate marker stream (prepared without keepFullRate)");
    }
    io::Recording r;
    r.format = "c3d";
    r.rateHz = 100.0;
    r.labels = d.model.mbLabels;
    r.labels.resize(std::min(r.labels.size(), mb.points));
    const size_t M = r.labels.size();
    const UniformStream* k = static_cast<size_t>(t.chosenKinect) < t.kinectFull.size()
                                 ? &t.kinectFull[static_cast<size_t>(t.chosenKinect)]
                                 : nullptr;
    const bool withKinect =
        k != nullptr && k->samples > 1 && k->points >= kKinectJoints && t.kinectToMb.valid;
    if (withKinect) {
        for (const std::string& name : d.model.kinectSdkNames) {
            r.labels.push_back("K_" + name);
        }
    }
    const size_t L = r.labels.size();
    r.times.resize(mb.samples);
    r.samples.assign(mb.samples * L, Vec3::Constant(NAN));
    r.missing.assign(mb.samples * L, 1);
    const RigidFit& g = t.kinectToMb;
    for (size_t f = 0; f < mb.samples; ++f) {
        r.times[f] = mb.timeAt(f);
        for (size_t p = 0; p < M; ++p) {
            const Vec3& v = mb.data[f * mb.points + p];
            if (v.allFinite()) {
                r.samples[f * L + p] = v;
                r.missing[f * L + p] = 0;
            }
        }
        if (!withKinect) {
            continue;
        }
        const double pos = (r.times[f] + t.kinectLagS - k->t0) * 100.0;
        if (pos < 0 || pos > static_cast<double>(k->samples - 1)) {
            continue;
        }
        const auto i0 = std::min(static_cast<size_t>(pos), k->samples - 2);
        const double w = pos - static_cast<double>(i0);
        for (size_t j = 0; j < kKinectJoints; ++j) {
            const Vec3 a = k->data[i0 * k->points + j];
            const Vec3 b = k->data[(i0 + 1) * k->points + j];
            const Vec3 v = g.scale * (g.R * ((1.0 - w) * a + w * b)) + g.t;
            if (v.allFinite()) {
                r.samples[f * L + M + j] = v;
                r.missing[f * L + M + j] = 0;
            }
        }
    }
    r.events = {{"start", t.mbEvents.startS}, {"end", t.mbEvents.endS}};
    return r;
}

} // namespace kinframe::pipeline
