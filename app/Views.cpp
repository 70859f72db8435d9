#include "Views.h"

#include "kinframe/pipeline/statistics.h"
#include "kinframe/pipeline/views.h"
#include "kinframe/scene/scene.h"

#include <QPainter>
#include <QSvgGenerator>

#include <cmath>

namespace kinframe::app {

bool saveWidgetPicture(QWidget* widget, const QString& path) {
    if (path.endsWith(QStringLiteral(".svg"))) {
        QSvgGenerator svg;
        svg.setFileName(path);
        svg.setSize(widget->size());
        svg.setViewBox(widget->rect());
        QPainter painter(&svg);
        widget->render(&painter);
        return painter.end();
    }
    return widget->grab().save(path, "PNG");
}

QColor getAxisColor(int axis) {
    const scene::Color c = axis == 0   ? scene::kXiColor
                           : axis == 1 ? scene::kZetaColor
                                       : scene::kEtaColor;
    return QColor::fromRgbF(static_cast<float>(c.r), static_cast<float>(c.g),
                            static_cast<float>(c.b));
}

namespace {
const QColor kOverlay[] = {QColor(140, 60, 160), QColor(200, 120, 20), QColor(20, 150, 150),
                           QColor(120, 120, 20), QColor(200, 60, 120), QColor(60, 90, 200),
                           QColor(90, 160, 60),  QColor(120, 80, 40)};
} // namespace

std::vector<widgets::PlotCurve> makeAngleCurves(const SessionController& c, size_t trial,
                                                Scope scope, int joint, int axis,
                                                const std::vector<std::string>& rows) {
    std::vector<widgets::PlotCurve> out;
    const auto* d = c.getData();
    if (d == nullptr || trial >= d->trials.size()) {
        return out;
    }
    const auto& snap = c.getSnapshot();
    const auto& t = d->trials[trial];
    std::vector<double> x(101);
    for (int p = 0; p <= 100; ++p) {
        x[static_cast<size_t>(p)] = p;
    }
    const QString band = c.getEdits().settings.band == BandMode::Thesis
                             ? QStringLiteral("band: mean of subject SDs")
                             : QStringLiteral("band: SD of subject means");
    auto add = [&](const QString& name, const QColor& color, const MeanSdCurve& m, bool dashed) {
        out.push_back({name, color, x, m.mean, m.sd, dashed});
    };
    if (scope == Scope::Cohort) {
        for (const auto& row : snap.tables.curves) {
            if (row.movement != t.movementIndex || row.joint != joint || row.axis != axis) {
                continue;
            }
            // The MB band over the subjects of the method shown first (its cell's subjects).
            if (row.system == "mb" && !rows.empty() && row.method == rows[0]) {
                add(QObject::tr("MB (n = %1, %2)").arg(row.curve.n).arg(band),
                    QColor(110, 110, 115), row.curve, false);
            }
        }
        for (size_t r = 0; r < rows.size(); ++r) {
            for (const auto& row : snap.tables.curves) {
                if (row.movement == t.movementIndex && row.joint == joint && row.axis == axis &&
                    row.system == "kinect" && row.method == rows[r]) {
                    add(QString::fromStdString(rows[r]),
                        r == 0 ? getAxisColor(axis) : kOverlay[r % 8], row.curve, r > 0);
                }
            }
        }
        return out;
    }
    // Subject or trial: the trials in scope, mean ± SD over them.
    const std::vector<size_t> trials = pipeline::selectScopeTrials(*d, trial, scope);
    std::vector<const std::vector<double>*> mb;
    for (size_t i : trials) {
        mb.push_back(&snap.mbAngles[i]);
    }
    add(QObject::tr("MB (n = %1)").arg(mb.size()), QColor(110, 110, 115),
        pipeline::calcScopeCurve(mb, joint, axis), false);
    for (size_t r = 0; r < rows.size(); ++r) {
        std::vector<const std::vector<double>*> k;
        for (size_t i : trials) {
            k.push_back(&snap.kinect[i].at(rows[r]));
        }
        add(QString::fromStdString(rows[r]), r == 0 ? getAxisColor(axis) : kOverlay[r % 8],
            pipeline::calcScopeCurve(k, joint, axis), r > 0);
    }
    return out;
}

std::vector<SyncTrace> makeSyncTraces(const SessionController& c, size_t trial) {
    std::vector<SyncTrace> out;
    const auto* d = c.getData();
    if (d == nullptr) {
        return out;
    }
    for (const auto& t : pipeline::makeSyncTraces(*d, trial)) {
        SyncTrace s;
        s.name = t.stream == "mb"
                     ? QObject::tr("MB %1 (centroid)").arg(QString::fromStdString(t.point))
                     : QObject::tr("Kinect %1 %2")
                           .arg(QString::fromStdString(t.stream.substr(6)))
                           .arg(QString::fromStdString(t.point));
        s.t = t.t;
        s.v = t.v;
        s.startS = t.startS;
        s.endS = t.endS;
        out.push_back(std::move(s));
    }
    return out;
}

} // namespace kinframe::app
