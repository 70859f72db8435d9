#pragma once
// The Kinect orthogonalisation methods (METHODS.md §4.1, §4.2).

#include "kinframe/geometry/frame.h"

#include <optional>
#include <span>
#include <string_view>

namespace kinframe {

/// TP three points; HH Householder; EB Eberly; SP square plate; SF spherical;
/// PM projection matrix; PT parallel transport; KS the sensor's own joint orientation
/// (METHODS.md §10), where the Kinect file has orientations. IK is no frame method: the fixed
/// row of a markerless tool's own joint angles (a trial's "angles" file), never a segment's
/// choice, so it is not in kAllMethods and findMethod does not name it.
enum class Method { TP, HH, EB, SP, SF, PM, PT, KS, IK };

inline constexpr Method kAllMethods[] = {Method::TP, Method::HH, Method::EB, Method::SP,
                                         Method::SF, Method::PM, Method::PT, Method::KS};

/// The method's two-letter name ("TP", "HH", …).
std::string_view toString(Method m);

/// The method named by s (exact, upper case), or nullopt.
std::optional<Method> findMethod(std::string_view s);

/// True for the methods that build a frame from n alone by a per-sample formula (HH EB SP SF PM).
bool isTwoPointFormula(Method m);

/// Output of a two-point method for one unit vector n: t ⊥ n, b ⊥ n, and the branch taken.
/// valid is false where the method is singular (SF at the poles).
struct TwoPoint {
    Vec3 t;
    Vec3 b;
    int branch = 0;
    bool valid = true;
};

/// The branch a two-point method takes for unit n (METHODS.md §4.2).
int calcBranch(Method m, const Vec3& n);

/// Evaluates method m on unit n in the branch it takes.
TwoPoint calcTwoPoint(Method m, const Vec3& n);

/// Evaluates the formula of the given branch of method m on unit n, even where another branch
/// would be taken (METHODS.md §4.3 exact mode). Precondition: branch is a branch of m.
TwoPoint calcTwoPointInBranch(Method m, const Vec3& n, int branch);

/// ζ = n, η = t, ξ = t × n (METHODS.md §4.2, assembling the frame).
Mat3 makeTwoPointFrame(const Vec3& n, const Vec3& t);

/// Which axis the first cross product yields in a three-point definition (§4.1).
enum class ThreePointKind { Eta, Xi };

/// A three-point frame and its conditioning |ζ̂ × u(a)|; R is NaN when invalid.
struct ThreePointFrame {
    Mat3 R;
    double conditioning = 0.0;
    bool valid = false;
};

/// Condition below which a three-point frame is reported as ill-conditioned.
inline constexpr double kIllConditioned = 0.05;

/// Three-point construction of §4.1 from longitudinal ζ, auxiliary a, kind and sign s = ±1.
ThreePointFrame calcThreePoint(const Vec3& zeta, const Vec3& a, ThreePointKind kind, double s);

} // namespace kinframe
