#pragma once
// Import of the UI-PRMD cohort as a session (`kinframe-cli import uiprmd`).

#include "kinframe/io/session.h"

#include <string>
#include <vector>

namespace kinframe::io {

/// The ten UI-PRMD movements as the dataset names them (m01 … m10), with the joints each
/// analyses, its primary axis and its representative points (README "A real cohort").
std::vector<MovementDef> getUiPrmdMovements();

/// The session of the UI-PRMD files under dir, to be written in outDir (not written here):
/// dir/Kinect/Positions/mMM_sSS_eEE_positions.txt[.gz] with its partner under Kinect/Angles,
/// and dir/Vicon/Positions/…_positions.txt[.gz] (the Vicon angles are not needed). One subject
/// per sSS (s01 …), one trial per repetition eEE of movement mMM; model plugin_gait, rates
/// 100/30 Hz, segmented (each system's repetitions cut separately), no static trial. A
/// repetition without its three files is noted and left out.
Result<Session> makeUiPrmdSession(const std::string& dir, const std::string& outDir,
                                  std::vector<std::string>* notes = nullptr);

} // namespace kinframe::io
