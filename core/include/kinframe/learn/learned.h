#pragma once
// LM, the learned method (docs/METHODS.md §15): per segment, a regression from features of the
// Kinect skeleton alone to the rotation that takes the statically aligned EB frame to the
// segment's reference frame. The learner is xgboost (gradient-boosted trees) or, as the
// baseline, a closed-form ridge regression; KinFrame writes the features, the targets and the
// rotation algebra.

#include "kinframe/model/segment_frames.h"
#include "kinframe/util/result.h"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace kinframe::learn {

/// The features' names, in the order of calcFeatures' columns.
const std::vector<std::string>& getFeatureNames();

/// The features of one segment at every sample of a Kinect series (sample-major, 25 joints or
/// 100 points per sample): samples × getFeatureNames().size() values, row-major; NaN where a
/// feature cannot be computed. ref is the segment's anchor, as for every method (§4.4). The
/// features read these joints and nothing else.
std::vector<float> calcFeatures(const SegmentDef& seg, std::span<const Vec3> joints, size_t samples,
                                const StaticReference& ref, Method base = Method::EB);

/// The frame LM corrects: EB (the default), PT, PW or TP, each as its method row computes it,
/// except that EB is statically aligned to TP at the anchor with the exact branch correction.
FrameSeries calcBaseSeries(const SegmentDef& seg, std::span<const Vec3> joints, size_t samples,
                           const StaticReference& ref, Method base = Method::EB);
/// The methods calcBaseSeries accepts.
bool isLearnedBase(Method m);
/// The names of the methods LM can correct (the method table's learnable bases, in its order).
std::vector<std::string> getLearnedBaseNames();

/// The rotation vector (axis · angle, radians) of a rotation, and back.
Vec3 toRotationVector(const Mat3& R);
Mat3 fromRotationVector(const Vec3& v);

/// One segment's regression: features → the three components of the correction's rotation
/// vector.
class Regressor {
  public:
    virtual ~Regressor() = default;
    /// rows × 3 predictions for rows × features values (NaN: missing).
    [[nodiscard]] virtual std::vector<double> predict(std::span<const float> x,
                                                      size_t rows) const = 0;
    /// The regressor as JSON (its learner's format inside), read back by loadModel.
    [[nodiscard]] virtual std::string toJson() const = 0;
};

/// Training rows of one segment: features and targets (rotation vectors), row-major.
struct TrainingSet {
    std::vector<float> x;
    std::vector<double> y; // rows × 3
    size_t rows = 0;
};

struct TrainOptions {
    std::string learner = "xgboost"; // or "ridge"
    int rounds = 100;                // xgboost boosting rounds
    int maxDepth = 3;
    double eta = 0.1;
    double ridgeLambda = 10.0; // on standardised features
    int threads = 0;           // 0: the machine's
    int smoothing = 21;        // samples of the predictions' moving average (odd, ≥ 1)
    Method base = Method::PT;  // the frame the model corrects
};

/// Trains one segment's regressor.
Result<std::unique_ptr<Regressor>> train(const TrainingSet& set, const TrainOptions& options);

/// A learned model: a regressor per segment it was trained for, and what it was trained on.
struct LearnedModel {
    std::string learner;
    std::string bodyModel;    // the segment preset the frames were defined by
    int smoothing = 5;        // samples of the centred moving average of the predicted corrections
    Method base = Method::EB; // the frame the regressors correct
    std::vector<std::string> segments;
    std::vector<std::unique_ptr<Regressor>> regressors; // per segment
    /// Segments where the cross-validation found LM no better than its base (`train --cv`):
    /// LM gives the base's frames there (the file's "base_only").
    std::vector<std::string> baseOnly;
    std::string info;      // the manifest without the regressors: sessions, features, scores (JSON)
    std::string signature; // a hash of the file's bytes (the analysis cache's key)

    /// The regressor of a segment, or null.
    [[nodiscard]] const Regressor* find(const std::string& segment) const;
};

/// Writes a model (atomically): the manifest (info) and every regressor.
Status saveModel(const LearnedModel& model, const std::string& path);
/// Reads a model written by saveModel; a clear error for anything else.
Result<std::shared_ptr<const LearnedModel>> loadModel(const std::string& path);

/// The model at an absolute path, read once per version of the file (its size and time):
/// null when it cannot be read (loadModel says why).
std::shared_ptr<const LearnedModel> findLoadedModel(const std::string& path);

/// LM's frames of a segment: the base frame times the predicted correction, the rotation
/// vectors smoothed over the model's smoothing samples. NaN where the base is invalid; all NaN
/// without a regressor for the segment; the base's frames for a segment of baseOnly.
FrameSeries calcLearnedSeries(const LearnedModel& model, const SegmentDef& seg,
                              std::span<const Vec3> joints, size_t samples,
                              const StaticReference& ref);

} // namespace kinframe::learn
