#pragma once
// View models: what each panel draws, computed from the controller's snapshot with core
// functions (the widgets only display the results).

#include "SessionController.h"
#include "kinframe/pipeline/views.h"
#include "kinframe/widgets/CurvePlot.h"

#include <QString>
#include <QWidget>
#include <vector>

namespace kinframe::app {

using Scope = pipeline::Scope;

/// MB and Kinect mean ± SD curves of one joint and axis for the scope around trial.
std::vector<widgets::PlotCurve> makeAngleCurves(const SessionController& c, size_t trial,
                                                Scope scope, int joint, int axis,
                                                const std::vector<std::string>& methodRows);

/// The representative trajectory (component of largest range) of each stream of a trial,
/// in its own clock: MB cluster centroid, Kinect 1 and Kinect 2 joint.
struct SyncTrace {
    QString name;
    std::vector<double> t;
    std::vector<double> v;
    double startS = 0;
    double endS = 0;
};
std::vector<SyncTrace> makeSyncTraces(const SessionController& c, size_t trial);

/// Saves a widget as PNG, or as SVG when path ends in .svg; false on failure.
bool saveWidgetPicture(QWidget* widget, const QString& path);

/// Colour of an axis (ξ blue, ζ green, η red) and of the reference (grey).
QColor getAxisColor(int axis);

} // namespace kinframe::app
