#pragma once
// The movements of METHODS.md §9, loaded from resources/movements.json.

#include "kinframe/util/result.h"

#include <optional>
#include <string>
#include <vector>

namespace kinframe {

struct MovementDef {
    std::string id;
    std::string name;
    std::string joint;               // the first analysed joint, e.g. "R_shoulder"
    std::vector<std::string> joints; // every analysed joint (curves and ranking), joint first
    int primaryAxis = 0;             // 0 ξ, 1 ζ, 2 η (the order angles are reported in)
    std::string kinectJoint;         // representative Kinect joint (thesis label)
    std::string mbCluster;           // representative MB cluster ("RFA", "RSK")
    /// True when the movement analyses the joint of this name.
    [[nodiscard]] bool analyses(const std::string& jointName) const;
};

/// Axis names of exports: "xi", "zeta", "eta".
inline constexpr const char* kAxisNames[3] = {"xi", "zeta", "eta"};

/// Loads movements.json; errors name the file and the entry at fault.
Result<std::vector<MovementDef>> loadMovements(const std::string& path);

/// Movement definitions from JSON text: {"movements": [...]} or a bare list (a session's own
/// `movements`); errors name source and the entry at fault.
Result<std::vector<MovementDef>> parseMovements(const std::string& jsonText,
                                                const std::string& source);

/// resources/movements.json of the source tree.
std::string getDefaultMovementsPath();

/// The movement with this id, or nullopt.
std::optional<MovementDef> findMovement(const std::vector<MovementDef>& all, const std::string& id);

} // namespace kinframe
