#pragma once
// The Kinect orthogonalisation methods (METHODS.md §4.1, §4.2).

#include "kinframe/geometry/frame.h"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace kinframe {

/// TP three points; HH Householder; EB Eberly; SP square plate; SF spherical; PM projection
/// matrix; PT parallel transport; KS the sensor's own joint orientation (METHODS.md §10), where
/// the Kinect file has orientations; PW the switching method (per sample the best-conditioned of
/// TP and the two-point methods, docs/METHODS.md §14); LM the learned method (a trained correction
/// of the EB frame, docs/METHODS.md §15), where a learned model is loaded. IK is no frame method:
/// the fixed row of a markerless tool's own joint angles (a trial's "angles" file), never a
/// segment's choice.
enum class Method { TP, HH, EB, SP, SF, PM, PT, KS, PW, LM, IK };

/// One method row: the only list of the methods. Its order is the order of every table, CSV,
/// combo box and help text.
struct MethodInfo {
    Method method;
    std::string_view name;  // two capital letters, as in every file
    std::string_view title; // what it is, for help texts and tooltips
    bool choosable;         // a segment's choice (every frame method; not IK)
    bool learnableBase;     // a frame LM can be trained to correct (`train --base`)
};

inline constexpr MethodInfo kMethodTable[] = {
    {Method::TP, "TP", "three points", true, true},
    {Method::HH, "HH", "Householder", true, false},
    {Method::EB, "EB", "Eberly", true, true},
    {Method::SP, "SP", "square plate", true, false},
    {Method::SF, "SF", "spherical", true, false},
    {Method::PM, "PM", "projection matrix", true, false},
    {Method::PT, "PT", "parallel transport", true, true},
    {Method::KS, "KS", "the sensor's joint orientations", true, false},
    {Method::PW, "PW", "switching, per sample the best-conditioned method", true, true},
    {Method::LM, "LM", "learned correction of a base frame (needs a learned model)", true, false},
    {Method::IK, "IK", "the tracker's own joint angles (a trial's angles file)", false, false},
};

namespace detail {
constexpr size_t countChoosable() {
    size_t n = 0;
    for (const MethodInfo& m : kMethodTable) {
        n += m.choosable ? 1 : 0;
    }
    return n;
}
template <size_t N> constexpr std::array<Method, N> listChoosable() {
    std::array<Method, N> out{};
    size_t i = 0;
    for (const MethodInfo& m : kMethodTable) {
        if (m.choosable) {
            out[i++] = m.method;
        }
    }
    return out;
}
} // namespace detail

/// The methods a segment can use, in table order.
inline constexpr auto kAllMethods = detail::listChoosable<detail::countChoosable()>();

/// The method's two-letter name ("TP", "HH", …).
std::string_view toString(Method m);

/// The method's row of kMethodTable.
const MethodInfo& getMethodInfo(Method m);

/// The choosable method named by s (case-insensitive), or nullopt.
std::optional<Method> findMethod(std::string_view s);

/// The choosable methods' names separated by spaces ("TP HH … LM"), for help and errors.
std::string getMethodNames();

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
