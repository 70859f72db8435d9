#pragma once
// Import of KERAAL Kinect + Vicon pairs as a session (`kinframe-cli import keraal`).

#include "kinframe/io/session.h"

#include <map>
#include <string>
#include <vector>

namespace kinframe::io {

/// The dataset's documented target for each segment of the thesis model (session `bodies`).
const std::map<std::string, std::string>& getKeraalBodyMap();

/// The session of the KERAAL pairs in dir, to be written in outDir (not written here): subjects
/// are patients (P1), movements exercises (elbows and shoulders analysed), repetitions trials;
/// nominal rates 60/30 Hz, streams started together, the documented body map anchored at rest,
/// no static trial. Files without their pair are noted and left out.
Result<Session> makeKeraalSession(const std::string& dir, const std::string& outDir,
                                  std::vector<std::string>* notes = nullptr);

} // namespace kinframe::io
