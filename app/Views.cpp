#include "Views.h"

#include "kinframe/pipeline/statistics.h"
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
std::vector<double> sliceCurve(const std::vector<double>& a, int joint, int axis) {
    const size_t off = (static_cast<size_t>(joint) * 3 + static_cast<size_t>(axis)) * 101;
    return std::vector<double>(a.begin() + static_cast<long>(off),
                               a.begin() + static_cast<long>(off + 101));
}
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
    std::vector<size_t> trials;
    for (size_t i = 0; i < d->trials.size(); ++i) {
        const auto& o = d->trials[i];
        const bool same = scope == Scope::Trial
                              ? i == trial
                              : (o.subject == t.subject && o.movement == t.movement);
        if (same && (!o.excluded || scope == Scope::Trial)) {
            trials.push_back(i);
        }
    }
    std::vector<std::vector<double>> mb;
    for (size_t i : trials) {
        mb.push_back(sliceCurve(snap.mbAngles[i], joint, axis));
    }
    add(QObject::tr("MB (n = %1)").arg(mb.size()), QColor(110, 110, 115), calcMeanSd(mb), false);
    for (size_t r = 0; r < rows.size(); ++r) {
        std::vector<std::vector<double>> k;
        for (size_t i : trials) {
            k.push_back(sliceCurve(snap.kinect[i].at(rows[r]), joint, axis));
        }
        add(QString::fromStdString(rows[r]), r == 0 ? getAxisColor(axis) : kOverlay[r % 8],
            calcMeanSd(k), r > 0);
    }
    if (scope == Scope::Trial) {
        for (auto& curve : out) {
            curve.sd.clear();
        }
    }
    return out;
}

std::vector<SyncTrace> makeSyncTraces(const SessionController& c, size_t trial) {
    std::vector<SyncTrace> out;
    const auto* d = c.getData();
    if (d == nullptr || trial >= d->trials.size()) {
        return out;
    }
    const auto& t = d->trials[trial];
    const auto& mv = d->movements[static_cast<size_t>(t.movementIndex)];
    const auto cluster = d->model.findCluster(mv.mbCluster);
    const auto joint = d->model.findKinectIndex(mv.kinectJoint);
    auto component = [](const std::vector<Vec3>& p) {
        const int axis = findLargestRangeAxis(p);
        std::vector<double> v;
        for (const auto& q : p) {
            v.push_back(q[axis]);
        }
        return v;
    };
    if (cluster) {
        SyncTrace s;
        s.name = QObject::tr("MB %1 (centroid)").arg(QString::fromStdString(mv.mbCluster));
        std::vector<Vec3> p;
        const size_t L = t.mbFull.points;
        for (size_t k = 0; k < t.mbFull.samples; ++k) {
            Vec3 m = Vec3::Zero();
            for (int idx : d->model.clusters[static_cast<size_t>(*cluster)].markers) {
                m += t.mbFull.data[k * L + static_cast<size_t>(idx)];
            }
            p.push_back(m / 4.0);
            s.t.push_back(t.mbFull.timeAt(k));
        }
        s.v = component(p);
        s.startS = t.mbEvents.startS;
        s.endS = t.mbEvents.endS;
        out.push_back(s);
    }
    for (size_t k = 0; k < t.kinectFull.size() && joint; ++k) {
        SyncTrace s;
        s.name = QObject::tr("Kinect %1 %2").arg(k + 1).arg(QString::fromStdString(mv.kinectJoint));
        std::vector<Vec3> p;
        for (size_t i = 0; i < t.kinectFull[k].samples; ++i) {
            p.push_back(t.kinectFull[k].data[i * 25 + static_cast<size_t>(*joint)]);
            s.t.push_back(t.kinectFull[k].timeAt(i));
        }
        s.v = component(p);
        s.startS = t.kinectEvents[k].startS;
        s.endS = t.kinectEvents[k].endS;
        out.push_back(s);
    }
    return out;
}

} // namespace kinframe::app
