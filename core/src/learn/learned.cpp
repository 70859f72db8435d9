#include "kinframe/learn/learned.h"

#include "kinframe/geometry/fit.h"
#include "kinframe/model/body_model.h"
#include "kinframe/util/files.h"
#include "kinframe/util/hash.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <xgboost/c_api.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

namespace kinframe::learn {

using nlohmann::json;

namespace {

// The Kinect v2 joints (SDK order) the features use: the body's 21 joints without the hand
// tips and thumbs, whose positions the sensor barely tracks.
constexpr size_t kFeatureJoints = 21;
constexpr size_t kSB = 0, kLH = 12, kRH = 16, kSS = 20;

std::span<const Vec3> sampleAt(std::span<const Vec3> joints, size_t k, size_t perSample) {
    return joints.subspan(k * perSample, perSample);
}

// The body frame at a sample: x to the right (left hip → right hip), y up the spine
// (spine base → spine shoulder, made orthogonal to x), z = x × y; and the trunk length.
bool calcBodyFrame(std::span<const Vec3> s, Mat3& B, double& length) {
    const Vec3 right = s[kRH] - s[kLH];
    const Vec3 up = s[kSS] - s[kSB];
    length = up.norm();
    if (!right.allFinite() || !up.allFinite() || right.norm() < 1e-6 || length < 1e-6) {
        return false;
    }
    const Vec3 x = right.normalized();
    const Vec3 yRaw = up - up.dot(x) * x;
    if (yRaw.norm() < 1e-6) {
        return false;
    }
    const Vec3 y = yRaw.normalized();
    B.col(0) = x;
    B.col(1) = y;
    B.col(2) = x.cross(y);
    return true;
}

void putMatrix(float* row, size_t& c, const Mat3& M) {
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            row[c++] = static_cast<float>(M(i, j));
        }
    }
}

void putVector(float* row, size_t& c, const Vec3& v) {
    for (int i = 0; i < 3; ++i) {
        row[c++] = static_cast<float>(v(i));
    }
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string encodeBase64(std::string_view in) {
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (size_t i = 0; i < in.size(); i += 3) {
        uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(in[i])) << 16;
        if (i + 1 < in.size()) {
            v |= static_cast<uint32_t>(static_cast<unsigned char>(in[i + 1])) << 8;
        }
        if (i + 2 < in.size()) {
            v |= static_cast<uint32_t>(static_cast<unsigned char>(in[i + 2]));
        }
        out += kBase64[(v >> 18) & 63];
        out += kBase64[(v >> 12) & 63];
        out += i + 1 < in.size() ? kBase64[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? kBase64[v & 63] : '=';
    }
    return out;
}

std::optional<std::string> decodeBase64(std::string_view in) {
    if (in.size() % 4 != 0) {
        return std::nullopt;
    }
    auto value = [](char ch) -> int {
        const char* p = std::strchr(kBase64, ch);
        return ch != '\0' && p != nullptr ? static_cast<int>(p - kBase64) : -1;
    };
    std::string out;
    for (size_t i = 0; i < in.size(); i += 4) {
        uint32_t v = 0;
        int pad = 0;
        for (size_t k = 0; k < 4; ++k) {
            const char ch = in[i + k];
            if (ch == '=' && i + 4 == in.size() && k >= 2) {
                ++pad;
                v <<= 6;
                continue;
            }
            const int d = value(ch);
            if (d < 0 || pad > 0) {
                return std::nullopt;
            }
            v = (v << 6) | static_cast<uint32_t>(d);
        }
        out += static_cast<char>((v >> 16) & 255);
        if (pad < 2) {
            out += static_cast<char>((v >> 8) & 255);
        }
        if (pad < 1) {
            out += static_cast<char>(v & 255);
        }
    }
    return out;
}

// ---- ridge: standardised features, an intercept, (XᵀX + λI) W = Xᵀ Y in closed form ----

class Ridge final : public Regressor {
  public:
    Eigen::VectorXd mean, sd;
    Eigen::MatrixXd W; // (features + 1) × 3, the last row the intercept

    std::vector<double> predict(std::span<const float> x, size_t rows) const override {
        const auto F = static_cast<size_t>(mean.size());
        std::vector<double> out(rows * 3);
        Eigen::VectorXd z(static_cast<long>(F + 1));
        for (size_t r = 0; r < rows; ++r) {
            for (size_t f = 0; f < F; ++f) {
                const double v = x[r * F + f];
                const auto i = static_cast<long>(f);
                z(i) = std::isfinite(v) ? (v - mean(i)) / sd(i) : 0.0; // missing: the mean
            }
            z(static_cast<long>(F)) = 1.0;
            const Eigen::Vector3d y = W.transpose() * z;
            for (int k = 0; k < 3; ++k) {
                out[r * 3 + static_cast<size_t>(k)] = y(k);
            }
        }
        return out;
    }

    std::string toJson() const override {
        json j;
        j["learner"] = "ridge";
        j["mean"] = std::vector<double>(mean.data(), mean.data() + mean.size());
        j["sd"] = std::vector<double>(sd.data(), sd.data() + sd.size());
        json w = json::array();
        for (long r = 0; r < W.rows(); ++r) {
            w.push_back({W(r, 0), W(r, 1), W(r, 2)});
        }
        j["weights"] = w;
        return j.dump();
    }
};

Result<std::unique_ptr<Regressor>> trainRidge(const TrainingSet& set, double lambda) {
    const size_t F = getFeatureNames().size();
    auto model = std::make_unique<Ridge>();
    model->mean = Eigen::VectorXd::Zero(static_cast<long>(F));
    model->sd = Eigen::VectorXd::Ones(static_cast<long>(F));
    std::vector<int> count(F, 0);
    Eigen::VectorXd sum2 = Eigen::VectorXd::Zero(static_cast<long>(F));
    for (size_t r = 0; r < set.rows; ++r) {
        for (size_t f = 0; f < F; ++f) {
            const double v = set.x[r * F + f];
            if (std::isfinite(v)) {
                model->mean(static_cast<long>(f)) += v;
                sum2(static_cast<long>(f)) += v * v;
                ++count[f];
            }
        }
    }
    for (size_t f = 0; f < F; ++f) {
        const auto i = static_cast<long>(f);
        if (count[f] > 0) {
            model->mean(i) /= count[f];
            const double var = sum2(i) / count[f] - model->mean(i) * model->mean(i);
            model->sd(i) = var > 1e-12 ? std::sqrt(var) : 1.0;
        }
    }
    const auto P = static_cast<long>(F + 1);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(P, P);
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(P, 3);
    Eigen::VectorXd z(P);
    for (size_t r = 0; r < set.rows; ++r) {
        for (size_t f = 0; f < F; ++f) {
            const double v = set.x[r * F + f];
            const auto i = static_cast<long>(f);
            z(i) = std::isfinite(v) ? (v - model->mean(i)) / model->sd(i) : 0.0;
        }
        z(P - 1) = 1.0;
        A.selfadjointView<Eigen::Lower>().rankUpdate(z);
        for (int k = 0; k < 3; ++k) {
            b.col(k) += z * set.y[r * 3 + static_cast<size_t>(k)];
        }
    }
    A.triangularView<Eigen::StrictlyUpper>() = A.transpose();
    for (long i = 0; i + 1 < P; ++i) {
        A(i, i) += lambda; // the intercept is not shrunk
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() != Eigen::Success) {
        return makeError("ridge regression: the normal equations could not be solved");
    }
    model->W = ldlt.solve(b);
    if (!model->W.allFinite()) {
        return makeError("ridge regression: the normal equations could not be solved");
    }
    return std::unique_ptr<Regressor>(std::move(model));
}

Result<std::unique_ptr<Regressor>> readRidge(const json& j, const std::string& file) {
    const size_t F = getFeatureNames().size();
    auto model = std::make_unique<Ridge>();
    const auto mean = j.at("mean").get<std::vector<double>>();
    const auto sd = j.at("sd").get<std::vector<double>>();
    const json& w = j.at("weights");
    if (mean.size() != F || sd.size() != F || !w.is_array() || w.size() != F + 1) {
        return makeError("a ridge regressor of " + std::to_string(F) + " features expected", file);
    }
    model->mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<long>(F));
    model->sd = Eigen::Map<const Eigen::VectorXd>(sd.data(), static_cast<long>(F));
    model->W.resize(static_cast<long>(F + 1), 3);
    for (size_t r = 0; r <= F; ++r) {
        const auto row = w.at(r).get<std::vector<double>>();
        if (row.size() != 3) {
            return makeError("ridge weights: 3 per row expected", file);
        }
        for (int k = 0; k < 3; ++k) {
            model->W(static_cast<long>(r), k) = row[static_cast<size_t>(k)];
        }
    }
    return std::unique_ptr<Regressor>(std::move(model));
}

// ---- xgboost: three boosters per segment, one per component of the rotation vector ----

std::string xgbError() {
    const char* e = XGBGetLastError();
    return std::string("xgboost: ") + (e != nullptr ? e : "unknown error");
}

class DMatrix {
  public:
    DMatrix(const float* x, size_t rows, size_t cols) {
        m_ok = XGDMatrixCreateFromMat(x, rows, cols, NAN, &m_h) == 0;
    }
    ~DMatrix() {
        if (m_ok) {
            XGDMatrixFree(m_h);
        }
    }
    DMatrix(const DMatrix&) = delete;
    DMatrix& operator=(const DMatrix&) = delete;
    [[nodiscard]] bool ok() const { return m_ok; }
    [[nodiscard]] DMatrixHandle get() const { return m_h; }

  private:
    DMatrixHandle m_h = nullptr;
    bool m_ok = false;
};

class Boosted final : public Regressor {
  public:
    std::array<BoosterHandle, 3> boosters{};
    std::array<std::string, 3> bytes; // each booster as saved (UBJSON)
    mutable std::mutex mutex;         // a booster's prediction buffer is its own

    Boosted() = default;
    Boosted(const Boosted&) = delete;
    Boosted& operator=(const Boosted&) = delete;
    ~Boosted() override {
        for (BoosterHandle h : boosters) {
            if (h != nullptr) {
                XGBoosterFree(h);
            }
        }
    }

    std::vector<double> predict(std::span<const float> x, size_t rows) const override {
        const size_t F = getFeatureNames().size();
        std::vector<double> out(rows * 3, NAN);
        if (rows == 0) {
            return out;
        }
        const DMatrix d(x.data(), rows, F);
        if (!d.ok()) {
            return out;
        }
        const std::lock_guard<std::mutex> lock(mutex);
        for (size_t k = 0; k < 3; ++k) {
            bst_ulong len = 0;
            const float* y = nullptr;
            if (XGBoosterPredict(boosters[k], d.get(), 0, 0, 0, &len, &y) != 0 || len != rows) {
                continue;
            }
            for (size_t r = 0; r < rows; ++r) {
                out[r * 3 + k] = y[r];
            }
        }
        return out;
    }

    std::string toJson() const override {
        json j;
        j["learner"] = "xgboost";
        j["format"] = "xgboost UBJSON model, base64";
        j["boosters"] = {encodeBase64(bytes[0]), encodeBase64(bytes[1]), encodeBase64(bytes[2])};
        return j.dump();
    }
};

// Keeps the booster's own bytes (the saved model) so that saving writes what was loaded.
bool saveBooster(BoosterHandle h, std::string& out) {
    bst_ulong len = 0;
    const char* data = nullptr;
    if (XGBoosterSaveModelToBuffer(h, R"({"format": "ubj"})", &len, &data) != 0) {
        return false;
    }
    out.assign(data, len);
    return true;
}

Result<std::unique_ptr<Regressor>> trainBoosted(const TrainingSet& set, const TrainOptions& o) {
    const size_t F = getFeatureNames().size();
    if (set.rows == 0) {
        return makeError("xgboost: no training rows");
    }
    const DMatrix d(set.x.data(), set.rows, F);
    if (!d.ok()) {
        return makeError(xgbError());
    }
    auto model = std::make_unique<Boosted>();
    const int threads = o.threads > 0
                            ? o.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    for (size_t k = 0; k < 3; ++k) {
        std::vector<float> label(set.rows);
        for (size_t r = 0; r < set.rows; ++r) {
            label[r] = static_cast<float>(set.y[r * 3 + k]);
        }
        if (XGDMatrixSetFloatInfo(d.get(), "label", label.data(), set.rows) != 0) {
            return makeError(xgbError());
        }
        DMatrixHandle dm[1] = {d.get()};
        BoosterHandle& h = model->boosters[k];
        if (XGBoosterCreate(dm, 1, &h) != 0) {
            return makeError(xgbError());
        }
        const std::string depth = std::to_string(o.maxDepth);
        const std::string eta = std::to_string(o.eta);
        const std::string nthread = std::to_string(threads);
        const std::pair<const char*, const char*> params[] = {{"objective", "reg:squarederror"},
                                                              {"tree_method", "hist"},
                                                              {"max_depth", depth.c_str()},
                                                              {"eta", eta.c_str()},
                                                              {"subsample", "0.8"},
                                                              {"colsample_bytree", "0.8"},
                                                              {"min_child_weight", "5"},
                                                              {"seed", "0"},
                                                              {"nthread", nthread.c_str()},
                                                              {"verbosity", "0"}};
        for (const auto& [key, value] : params) {
            if (XGBoosterSetParam(h, key, value) != 0) {
                return makeError(xgbError());
            }
        }
        for (int it = 0; it < o.rounds; ++it) {
            if (XGBoosterUpdateOneIter(h, it, d.get()) != 0) {
                return makeError(xgbError());
            }
        }
        // Predictions run inside the analysis's own threads: one thread each.
        if (XGBoosterSetParam(h, "nthread", "1") != 0 || !saveBooster(h, model->bytes[k])) {
            return makeError(xgbError());
        }
    }
    return std::unique_ptr<Regressor>(std::move(model));
}

Result<std::unique_ptr<Regressor>> readBoosted(const json& j, const std::string& file) {
    const json& b = j.at("boosters");
    if (!b.is_array() || b.size() != 3) {
        return makeError("an xgboost regressor of 3 boosters expected", file);
    }
    auto model = std::make_unique<Boosted>();
    for (size_t k = 0; k < 3; ++k) {
        const auto bytes = decodeBase64(b.at(k).get<std::string>());
        if (!bytes) {
            return makeError("a booster that is not base64", file);
        }
        BoosterHandle& h = model->boosters[k];
        if (XGBoosterCreate(nullptr, 0, &h) != 0 ||
            XGBoosterLoadModelFromBuffer(h, bytes->data(), bytes->size()) != 0 ||
            XGBoosterSetParam(h, "nthread", "1") != 0) {
            return makeError(xgbError(), file);
        }
        model->bytes[k] = *bytes;
    }
    return std::unique_ptr<Regressor>(std::move(model));
}

} // namespace

const std::vector<std::string>& getFeatureNames() {
    static const std::vector<std::string> names = [] {
        static const char* joints[kFeatureJoints] = {"SB",  "SM", "N",  "H",  "LS",  "LE", "LW",
                                                     "LHN", "RS", "RE", "RW", "RHN", "LH", "LK",
                                                     "LA",  "LF", "RH", "RK", "RA",  "RF", "SS"};
        std::vector<std::string> out;
        for (const char* j : joints) {
            for (const char* a : {"x", "y", "z"}) {
                out.push_back(std::string("body_") + j + "_" + a);
            }
        }
        for (const char* m : {"body_in_camera", "base_in_body"}) {
            for (int i = 0; i < 3; ++i) {
                for (int k = 0; k < 3; ++k) {
                    out.push_back(std::string(m) + "_" + std::to_string(i) + std::to_string(k));
                }
            }
        }
        for (const char* m : {"tp_from_base", "pt_from_base", "ks_from_base", "n_velocity"}) {
            for (const char* a : {"x", "y", "z"}) {
                out.push_back(std::string(m) + "_" + a);
            }
        }
        out.emplace_back("tp_conditioning");
        out.emplace_back("two_point_eb_margin_deg");
        return out;
    }();
    return names;
}

bool isLearnedBase(Method m) {
    for (const MethodInfo& info : kMethodTable) {
        if (info.method == m) {
            return info.learnableBase;
        }
    }
    return false;
}

std::vector<std::string> getLearnedBaseNames() {
    std::vector<std::string> out;
    for (const MethodInfo& info : kMethodTable) {
        if (info.learnableBase) {
            out.emplace_back(info.name);
        }
    }
    return out;
}

FrameSeries calcBaseSeries(const SegmentDef& seg, std::span<const Vec3> joints, size_t samples,
                           const StaticReference& ref, Method base) {
    const SegmentSettings s =
        base == Method::EB ? SegmentSettings{Method::EB, AlignMode::Static, BranchMode::Exact}
                           : SegmentSettings{base};
    return calcKinectSegmentSeries(seg, joints, samples, s, ref);
}

Vec3 toRotationVector(const Mat3& R) {
    const Eigen::AngleAxisd aa(R);
    return aa.axis() * aa.angle();
}

Mat3 fromRotationVector(const Vec3& v) {
    const double angle = v.norm();
    if (angle < 1e-15) {
        return Mat3::Identity();
    }
    return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

std::vector<float> calcFeatures(const SegmentDef& seg, std::span<const Vec3> joints, size_t samples,
                                const StaticReference& ref, Method baseMethod) {
    const size_t F = getFeatureNames().size();
    std::vector<float> out(samples * F, NAN);
    const size_t perSample = samples == 0 ? 0 : joints.size() / samples;
    if (perSample < kKinectJoints) {
        return out;
    }
    const FrameSeries base = calcBaseSeries(seg, joints, samples, ref, baseMethod);
    const FrameSeries tp = calcKinectSegmentSeries(seg, joints, samples, {Method::TP}, ref);
    const FrameSeries pt = calcKinectSegmentSeries(seg, joints, samples, {Method::PT}, ref);
    const FrameSeries ks = calcKinectSegmentSeries(seg, joints, samples, {Method::KS}, ref);
    std::vector<Vec3> n(samples);
    for (size_t k = 0; k < samples; ++k) {
        n[k] = calcTwoPointDirection(seg, sampleAt(joints, k, perSample));
    }
    for (size_t k = 0; k < samples; ++k) {
        const auto s = sampleAt(joints, k, perSample);
        float* row = out.data() + k * F;
        size_t c = 0;
        Mat3 B;
        double length = 0;
        const bool body = calcBodyFrame(s, B, length);
        for (size_t j = 0; j < kFeatureJoints; ++j) {
            if (body && s[j].allFinite()) {
                putVector(row, c, B.transpose() * (s[j] - s[kSB]) / length);
            } else {
                c += 3;
            }
        }
        const Mat3& R = base.R[k];
        const bool baseOk = R.allFinite();
        if (body) {
            putMatrix(row, c, B);
        } else {
            c += 9;
        }
        if (body && baseOk) {
            putMatrix(row, c, B.transpose() * R);
        } else {
            c += 9;
        }
        for (const FrameSeries* other : {&tp, &pt, &ks}) {
            if (baseOk && other->R[k].allFinite()) {
                putVector(row, c, toRotationVector(R.transpose() * other->R[k]));
            } else {
                c += 3;
            }
        }
        // The two-point direction's velocity in the body frame (central differences, one-sided
        // at the ends), per normalised sample.
        const size_t a = k == 0 ? 0 : k - 1;
        const size_t b = k + 1 < samples ? k + 1 : k;
        if (body && b > a && n[a].allFinite() && n[b].allFinite()) {
            putVector(row, c, B.transpose() * (n[b] - n[a]) / static_cast<double>(b - a));
        } else {
            c += 3;
        }
        const ThreePointFrame t3 = calcThreePoint(seg.kinect.zeta.calc(s), seg.kinect.a.calc(s),
                                                  seg.kinect.kind, seg.kinect.s);
        row[c++] = t3.valid ? static_cast<float>(t3.conditioning) : NAN;
        row[c++] = n[k].allFinite() ? static_cast<float>(calcEbMarginDeg(n[k])) : NAN;
    }
    return out;
}

Result<std::unique_ptr<Regressor>> train(const TrainingSet& set, const TrainOptions& options) {
    if (set.x.size() != set.rows * getFeatureNames().size() || set.y.size() != set.rows * 3) {
        return makeError("training set: features and targets of different lengths");
    }
    if (options.learner == "ridge") {
        return trainRidge(set, options.ridgeLambda);
    }
    if (options.learner == "xgboost") {
        return trainBoosted(set, options);
    }
    return makeError("learner \"" + options.learner + "\": expected xgboost or ridge");
}

const Regressor* LearnedModel::find(const std::string& segment) const {
    for (size_t i = 0; i < segments.size() && i < regressors.size(); ++i) {
        if (segments[i] == segment) {
            return regressors[i].get();
        }
    }
    return nullptr;
}

Status saveModel(const LearnedModel& model, const std::string& path) {
    json j = model.info.empty() ? json::object() : json::parse(model.info);
    j["format"] = "kinframe learned model";
    j["version"] = 1;
    j["learner"] = model.learner;
    j["model"] = model.bodyModel;
    j["smoothing_samples"] = model.smoothing;
    j["base"] = toString(model.base);
    j["features"] = getFeatureNames();
    json segs = json::array(); // in the model's order
    for (size_t i = 0; i < model.segments.size(); ++i) {
        json r = json::parse(model.regressors[i]->toJson());
        r["segment"] = model.segments[i];
        segs.push_back(r);
    }
    j["segments"] = segs;
    j["base_only"] = model.baseOnly;
    return util::writeFileAtomically(path, j.dump(1) + "\n");
}

Result<std::shared_ptr<const LearnedModel>> loadModel(const std::string& path) {
    auto text = util::readWholeFile(path);
    if (!text) {
        return text.error();
    }
    json j;
    try {
        j = json::parse(*text);
    } catch (const json::exception& e) {
        return makeError(std::string("not JSON: ") + e.what(), path);
    }
    const auto isString = [&j](const char* key) {
        return j.contains(key) && j.at(key).is_string();
    };
    if (!j.is_object() || !isString("format") ||
        j.at("format").get<std::string>() != "kinframe learned model") {
        return makeError("expected a KinFrame learned model (\"format\": \"kinframe learned "
                         "model\", written by kinframe-cli train)",
                         path);
    }
    if (!j.contains("version") || j.at("version") != json(1)) {
        return makeError("learned model version " + j.value("version", json()).dump() +
                             ": this KinFrame reads version 1",
                         path);
    }
    if (!j.contains("features") || j.at("features") != json(getFeatureNames())) {
        return makeError("the model's features are not this KinFrame's (" +
                             std::to_string(getFeatureNames().size()) +
                             " features): train it again",
                         path);
    }
    auto model = std::make_shared<LearnedModel>();
    try {
        if (!isString("learner") || !j.at("segments").is_array()) {
            return makeError("a learned model needs \"learner\" and a list \"segments\"", path);
        }
        model->learner = j.at("learner").get<std::string>();
        model->bodyModel = j.value("model", "");
        model->smoothing = j.value("smoothing_samples", 5);
        const auto base = findMethod(j.value("base", "EB"));
        if (!base || !isLearnedBase(*base)) {
            std::string names;
            for (const std::string& n : getLearnedBaseNames()) {
                names += (names.empty() ? "" : ", ") + n;
            }
            return makeError("base: expected one of " + names + ", found " +
                                 j.value("base", json()).dump(),
                             path);
        }
        model->base = *base;
        if (model->smoothing < 1 || model->smoothing > 101) {
            return makeError("smoothing_samples: expected 1 … 101", path);
        }
        for (const json& r : j.at("segments")) {
            const std::string name = r.at("segment").get<std::string>();
            const std::string learner = r.at("learner").get<std::string>();
            auto reg = learner == "ridge"     ? readRidge(r, path)
                       : learner == "xgboost" ? readBoosted(r, path)
                                              : Result<std::unique_ptr<Regressor>>(makeError(
                                                    "segment " + name + ": learner \"" + learner +
                                                        "\", expected xgboost or ridge",
                                                    path));
            if (!reg) {
                return reg.error();
            }
            model->segments.push_back(name);
            model->regressors.push_back(std::move(*reg));
        }
        if (j.contains("base_only")) {
            if (!j.at("base_only").is_array()) {
                return makeError("base_only: expected a list of segment names", path);
            }
            for (const json& s : j.at("base_only")) {
                if (!s.is_string() || std::find(model->segments.begin(), model->segments.end(),
                                                s.get<std::string>()) == model->segments.end()) {
                    return makeError("base_only: " + s.dump() +
                                         " is not a segment the model was trained for",
                                     path);
                }
                model->baseOnly.push_back(s.get<std::string>());
            }
        }
    } catch (const json::exception& e) {
        return makeError(std::string("learned model: ") + e.what(), path);
    }
    j.erase("segments");
    j.erase("base_only");
    model->info = j.dump();
    model->signature = util::hashBytes(*text);
    return std::shared_ptr<const LearnedModel>(std::move(model));
}

std::shared_ptr<const LearnedModel> findLoadedModel(const std::string& path) {
    static std::mutex mutex;
    // Never destroyed: at exit xgboost's own globals may already be gone, and freeing a booster
    // then writes into freed memory.
    static auto& cache =
        *new std::map<std::string, std::pair<std::string, std::shared_ptr<const LearnedModel>>>();
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    const auto time = std::filesystem::last_write_time(path, ec);
    if (ec) {
        return nullptr;
    }
    const std::string version =
        std::to_string(size) + ":" + std::to_string(time.time_since_epoch().count());
    const std::lock_guard<std::mutex> lock(mutex);
    auto& entry = cache[path];
    if (entry.first != version || !entry.second) {
        auto m = loadModel(path);
        entry = {version, m ? *m : nullptr};
    }
    return entry.second;
}

FrameSeries calcLearnedSeries(const LearnedModel& model, const SegmentDef& seg,
                              std::span<const Vec3> joints, size_t samples,
                              const StaticReference& ref) {
    FrameSeries out;
    out.R.assign(samples, makeNanMatrix());
    out.flags.assign(samples, kFlagInvalid);
    const Regressor* reg = model.find(seg.name);
    if (reg == nullptr || samples == 0) {
        return out;
    }
    const FrameSeries base = calcBaseSeries(seg, joints, samples, ref, model.base);
    if (std::find(model.baseOnly.begin(), model.baseOnly.end(), seg.name) != model.baseOnly.end()) {
        return base; // gated: the cross-validation found LM no better than its base here
    }
    const std::vector<float> x = calcFeatures(seg, joints, samples, ref, model.base);
    const std::vector<double> y = reg->predict(x, samples);
    // A centred moving average of the rotation vectors over the valid samples.
    const size_t half = static_cast<size_t>(std::max(1, model.smoothing)) / 2;
    for (size_t k = 0; k < samples; ++k) {
        if (!base.R[k].allFinite()) {
            continue;
        }
        Vec3 sum = Vec3::Zero();
        int n = 0;
        for (size_t i = k >= half ? k - half : 0; i <= k + half && i < samples; ++i) {
            const Vec3 v(y[i * 3], y[i * 3 + 1], y[i * 3 + 2]);
            if (base.R[i].allFinite() && v.allFinite()) {
                sum += v;
                ++n;
            }
        }
        if (n == 0) {
            continue;
        }
        out.R[k] = base.R[k] * fromRotationVector(sum / n);
        out.flags[k] = base.flags[k];
    }
    return out;
}

} // namespace kinframe::learn
