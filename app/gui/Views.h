#pragma once
// The controller's snapshot as the widgets' angle source.

#include "SessionController.h"
#include "kinframe/widgets/Panels.h"

namespace kinframe::app {

/// Per-trial MB and method-row angles from the controller's current snapshot.
widgets::AngleSource makeAngleSource(const SessionController& c);

} // namespace kinframe::app
