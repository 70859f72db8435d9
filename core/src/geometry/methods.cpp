#include "kinframe/geometry/methods.h"

#include <cctype>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace kinframe {

const MethodInfo& getMethodInfo(Method m) {
    for (const MethodInfo& info : kMethodTable) {
        if (info.method == m) {
            return info;
        }
    }
    throw std::logic_error("method missing from kMethodTable");
}

std::string_view toString(Method m) {
    return getMethodInfo(m).name;
}

std::optional<Method> findMethod(std::string_view s) {
    // Case-insensitive: "tp" is TP (the names are two capital letters).
    for (Method m : kAllMethods) {
        const std::string_view name = toString(m);
        bool same = name.size() == s.size();
        for (size_t i = 0; same && i < s.size(); ++i) {
            same = std::toupper(static_cast<unsigned char>(s[i])) == name[i];
        }
        if (same) {
            return m;
        }
    }
    return std::nullopt;
}

std::string getMethodNames() {
    std::string out;
    for (Method m : kAllMethods) {
        out += (out.empty() ? "" : " ") + std::string(toString(m));
    }
    return out;
}

bool isTwoPointFormula(Method m) {
    return m == Method::HH || m == Method::EB || m == Method::SP || m == Method::SF ||
           m == Method::PM;
}

namespace {

// PM: index of the median component of n, ties to the lowest index (METHODS.md §4.2).
int pmAxis(const Vec3& n) {
    std::array<double, 3> v{n.x(), n.y(), n.z()};
    std::array<double, 3> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[1];
    for (int k = 0; k < 3; ++k) {
        if (v[static_cast<size_t>(k)] == median) {
            return k;
        }
    }
    return 1; // unreachable for finite n
}

TwoPoint householder(const Vec3& n, int branch) {
    const double nx = n.x(), ny = n.y(), nz = n.z();
    TwoPoint r;
    r.branch = branch;
    if (branch == 0) {
        const double d = 1.0 + nx;
        r.t = Vec3(-ny, 1.0 - ny * ny / d, -ny * nz / d);
        r.b = Vec3(-nz, -ny * nz / d, 1.0 - nz * nz / d);
    } else {
        const double d = nx - 1.0;
        r.t = Vec3(ny, 1.0 + ny * ny / d, ny * nz / d);
        r.b = Vec3(nz, ny * nz / d, 1.0 + nz * nz / d);
    }
    r.valid = r.t.allFinite() && r.b.allFinite();
    return r;
}

TwoPoint eberly(const Vec3& n, int branch) {
    TwoPoint r;
    r.branch = branch;
    if (branch == 0) {
        r.t = Vec3(-n.z(), 0.0, n.x()) / std::sqrt(n.x() * n.x() + n.z() * n.z());
    } else {
        r.t = Vec3(0.0, n.z(), -n.y()) / std::sqrt(n.y() * n.y() + n.z() * n.z());
    }
    r.b = n.cross(r.t);
    r.valid = r.t.allFinite();
    return r;
}

TwoPoint squarePlate(const Vec3& n, int branch) {
    TwoPoint r;
    r.branch = branch;
    const Vec3 v =
        branch == 0 ? Vec3(n.x() + 1.0, n.y() - 1.0, n.z()) : Vec3(n.x() - 1.0, n.y() - 1.0, n.z());
    r.t = n.cross(v).normalized();
    r.b = n.cross(r.t).normalized();
    r.valid = r.t.allFinite() && r.b.allFinite() && n.cross(v).norm() > 0.0;
    return r;
}

TwoPoint spherical(const Vec3& n) {
    TwoPoint r;
    r.branch = 0;
    const double theta = std::atan2(n.y(), n.x());
    const double phi = std::acos(std::clamp(n.z(), -1.0, 1.0));
    r.t = Vec3(std::cos(theta) * std::cos(phi), std::sin(theta) * std::cos(phi), -std::sin(phi));
    r.b = Vec3(-std::sin(theta), std::cos(theta), 0.0);
    r.valid = std::hypot(n.x(), n.y()) >= 1e-6;
    return r;
}

TwoPoint projectionMatrix(const Vec3& n, int branch) {
    const int k = branch / 2;
    const bool negative = (branch % 2) != 0;
    const Vec3 ek = Vec3::Unit(k);
    const Vec3 d = negative ? Vec3(-n) : n;
    // Rodrigues rotation taking e_k onto d.
    const Vec3 axis = ek.cross(d);
    const double s = axis.norm();
    const double c = std::clamp(ek.dot(d), -1.0, 1.0);
    Mat3 R = Mat3::Identity();
    if (s > 0.0) {
        const double angle = std::atan2(s, c);
        R = Eigen::AngleAxisd(angle, axis / s).toRotationMatrix();
    } else if (c < 0.0) {
        // d = −e_k: any half turn about an axis ⊥ e_k; the next basis vector keeps it determinate.
        R = Eigen::AngleAxisd(M_PI, Vec3::Unit((k + 1) % 3)).toRotationMatrix();
    }
    TwoPoint r;
    r.branch = branch;
    r.t = R * Vec3::Unit((k + 1) % 3);
    r.b = R * Vec3::Unit((k + 2) % 3);
    r.valid = true;
    return r;
}

} // namespace

int calcBranch(Method m, const Vec3& n) {
    switch (m) {
    case Method::HH:
        return n.x() >= 0.0 ? 0 : 1;
    case Method::EB:
        return std::abs(n.x()) >= std::abs(n.y()) ? 0 : 1;
    case Method::SP:
        return n.x() * n.y() >= 0.0 ? 0 : 1;
    case Method::PM: {
        const int k = pmAxis(n);
        return 2 * k + (n[k] < 0.0 ? 1 : 0);
    }
    default:
        return 0;
    }
}

TwoPoint calcTwoPointInBranch(Method m, const Vec3& n, int branch) {
    switch (m) {
    case Method::HH:
        return householder(n, branch);
    case Method::EB:
        return eberly(n, branch);
    case Method::SP:
        return squarePlate(n, branch);
    case Method::SF:
        return spherical(n);
    case Method::PM:
        return projectionMatrix(n, branch);
    default:
        throw std::logic_error("calcTwoPointInBranch: not a two-point formula method");
    }
}

TwoPoint calcTwoPoint(Method m, const Vec3& n) {
    return calcTwoPointInBranch(m, n, calcBranch(m, n));
}

Mat3 makeTwoPointFrame(const Vec3& n, const Vec3& t) {
    Mat3 R;
    R.col(0) = t;
    R.col(1) = n;
    R.col(2) = t.cross(n);
    return R;
}

ThreePointFrame calcThreePoint(const Vec3& zeta, const Vec3& a, ThreePointKind kind, double s) {
    ThreePointFrame out;
    out.R = makeNanMatrix();
    const auto zHat = findUnit(zeta);
    const auto aHat = findUnit(a);
    if (!zHat || !aHat) {
        return out;
    }
    out.conditioning = zHat->cross(*aHat).norm();
    const auto first = findUnit(s * a.cross(*zHat));
    if (!first) {
        return out;
    }
    if (kind == ThreePointKind::Eta) {
        out.R.col(0) = *first;
        out.R.col(1) = *zHat;
        out.R.col(2) = first->cross(*zHat);
    } else {
        out.R.col(2) = *first;
        out.R.col(1) = *zHat;
        out.R.col(0) = zHat->cross(*first);
    }
    out.valid = true;
    return out;
}

} // namespace kinframe
