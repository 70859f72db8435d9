#pragma once
// What the text readers share: opening a file (LineReader, parser, finishRead), appending a
// position, reading an orientation quaternion.

#include "kinframe/io/recording.h"
#include "kinframe/io/text.h"

#include <Eigen/Core>

#include <limits>
#include <string>

namespace kinframe::io::detail {

/// Appends one sample of a label: missing (NaN, flagged) when untracked, NaN, or exactly 0, 0, 0
/// (what Kinect recorders write for a joint they did not see).
inline void pushPosition(Recording& r, const Vec3& p, bool untracked) {
    const bool miss =
        untracked || p.array().isNaN().any() || (p.x() == 0 && p.y() == 0 && p.z() == 0);
    r.samples.push_back(miss ? Vec3(Vec3::Constant(std::numeric_limits<double>::quiet_NaN())) : p);
    r.missing.push_back(miss ? 1 : 0);
}

/// How a file orders the four numbers of an orientation quaternion.
enum class QuaternionOrder { Wxyz, Xyzw };

/// Four numbers as a unit quaternion (w, x, y, z); all zeros (the Kinect SDK's "none"), a norm
/// far from 1 or a non-finite number give NaN.
inline Eigen::Vector4d toQuaternion(const double* v, QuaternionOrder order) {
    const Eigen::Vector4d q = order == QuaternionOrder::Wxyz
                                  ? Eigen::Vector4d(v[0], v[1], v[2], v[3])
                                  : Eigen::Vector4d(v[3], v[0], v[1], v[2]);
    const double n = q.norm();
    if (!(n > 0.5 && n < 1.5)) {
        return Eigen::Vector4d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return q / n;
}

template <class F> Result<Recording> readTextFile(const std::string& path, F&& parse) {
    auto in = LineReader::open(path);
    if (!in) {
        return in.error();
    }
    return finishRead(parse(*in));
}

} // namespace kinframe::io::detail
