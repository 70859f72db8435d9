#include "Render.h"

#include "MainWindow.h"
#include "kinframe/scene/trial_scene.h"
#include "kinframe/widgets/CurvePlot.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QPainter>
#include <QSvgGenerator>
#include <QTemporaryDir>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <vector>

namespace kinframe::app {

namespace {

// Waits for loaded() or failed(); false on failure.
bool waitLoaded(SessionController& c, int timeoutMs = 600000) {
    QEventLoop loop;
    bool ok = false;
    QObject::connect(&c, &SessionController::loaded, &loop, [&] {
        ok = true;
        loop.quit();
    });
    QObject::connect(&c, &SessionController::failed, &loop, [&](const QString& msg) {
        std::fprintf(stderr, "%s\n", qPrintable(msg));
        loop.quit();
    });
    QTimer::singleShot(timeoutMs, &loop, &QEventLoop::quit);
    loop.exec();
    return ok;
}

} // namespace

int runGuiBenchmark(const QString& session) {
    // A window opened on the session: seconds to loaded and to the first frame drawn.
    QElapsedTimer clock;
    auto openTimed = [&](MainWindow& win) -> std::optional<std::pair<double, double>> {
        win.resize(1400, 900);
        win.show();
        clock.restart();
        win.openSession(session);
        if (!waitLoaded(*win.getController())) {
            return std::nullopt;
        }
        const double loadedS = clock.elapsed() / 1000.0;
        QApplication::processEvents(); // the window's own handlers draw the first trial
        win.repaint();
        return std::make_pair(loadedS, clock.elapsed() / 1000.0);
    };
    // The prepared-trial cache in a folder of this run's own: the first open finds it empty
    // (cold: every trial prepared from its recordings and written), the second reads it.
    QTemporaryDir cacheDir;
    qputenv("KINFRAME_CACHE_DIR", cacheDir.path().toLocal8Bit());
    double coldS = 0;
    {
        MainWindow cold;
        const auto t = openTimed(cold);
        if (!t) {
            return 1;
        }
        coldS = t->second;
    }
    std::printf("cold open: %.2f s (an empty prepared-trial cache: every trial prepared from its "
                "recordings and written to the cache; aim < 25 s)\n",
                coldS);
    MainWindow w;
    const auto opened = openTimed(w);
    if (!opened) {
        return 1;
    }
    const auto [loadedS, openS] = *opened;
    std::printf("open to first rendered frame: %.2f s (the second open, from the prepared-trial "
                "cache; aim < 2 s; loading and analysis %.2f s, the shown trial's full-rate "
                "streams and drawing %.2f s)\n",
                openS, loadedS, openS - loadedS);

    // From the analysis cache the window shows the tables and the selected methods' series;
    // every other method row is computed in the background after that. The method changes
    // below start from the whole analysis.
    auto* c = w.getController();
    if (c->isBusy()) {
        QEventLoop idle;
        QObject::connect(c, &SessionController::busyChanged, &idle, [&](bool busy) {
            if (!busy) {
                idle.quit();
            }
        });
        idle.exec();
    }
    std::printf("every method row computed: %.2f s from the open's start (%s)\n",
                clock.elapsed() / 1000.0,
                c->getSnapshot().partial ? "not complete"
                                         : "the window usable meanwhile; the plots of other "
                                           "method rows are drawn when it ends");

    // Method change to updated plots: analysisUpdated() runs the window's refresh first. Each
    // change gives R_forearm a method it has not had in this run (the figure, the median of
    // seven); then seven changes that also move its alignment and branch mode to combinations
    // not used before, which recompute every method row of the trials.
    const io::Edits original = c->getEdits();
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    // Per change: the recomputation's own time (in the background) and the drawing after the
    // window's handlers.
    std::vector<double> background, drawing;
    auto timeChanges = [&](const std::vector<SegmentSettings>& changes) {
        std::vector<double> ms;
        background.clear();
        drawing.clear();
        for (const SegmentSettings& change : changes) {
            io::Edits e = c->getEdits();
            e.methods["R_forearm"] = change;
            QEventLoop loop;
            QObject::connect(c, &SessionController::analysisUpdated, &loop, &QEventLoop::quit);
            clock.restart();
            c->applyEdits(e, QStringLiteral("benchmark"));
            loop.exec(); // the window's own analysisUpdated() handlers have run
            const double handled = static_cast<double>(clock.elapsed());
            QApplication::processEvents(); // and drawn
            ms.push_back(static_cast<double>(clock.elapsed()));
            background.push_back(1000.0 * c->getSnapshot().seconds);
            drawing.push_back(ms.back() - handled);
        }
        QString each;
        for (double v : ms) {
            each += QStringLiteral(" %1").arg(v, 0, 'f', 0);
        }
        return std::make_pair(median(ms), each);
    };
    const SegmentSettings now = c->getEdits().getSegmentSettings("R_forearm");
    std::vector<SegmentSettings> methods;
    for (Method m : {Method::EB, Method::HH, Method::SP, Method::SF, Method::PM, Method::PT,
                     Method::KS, Method::TP}) {
        if (m != now.method && methods.size() < 7) {
            methods.push_back({m, now.align, now.branch});
        }
    }
    const auto [methodMs, methodEach] = timeChanges(methods);
    std::printf("method change to updated plots: %.0f ms (median of %zu changes to methods not "
                "chosen before:%s ms; aim < 100 ms; medians: the background recomputation "
                "%.0f ms, drawing %.0f ms, the rest the window's handlers and event delivery)\n",
                methodMs, methods.size(), qPrintable(methodEach), median(background),
                median(drawing));
    const auto [fullMs, fullEach] = timeChanges({
        {Method::EB, AlignMode::Static, BranchMode::Thesis},
        {Method::HH, AlignMode::Quadrant, BranchMode::None},
        {Method::SP, AlignMode::Static, BranchMode::None},
        {Method::SF, AlignMode::Quadrant, BranchMode::Thesis},
        {Method::PM, AlignMode::Static, BranchMode::Exact},
        {Method::PT, AlignMode::Quadrant, BranchMode::Exact},
        {Method::EB, AlignMode::Off, BranchMode::None},
    });
    std::printf("method, alignment and branch change to updated plots: %.0f ms (median of 7 "
                "settings not computed before:%s ms)\n",
                fullMs, qPrintable(fullEach));

    // Offscreen playback at 1280×720.
    const auto [d, shown] = c->getDisplayTrial(0);
    const auto view = scene::makeTrialView(*d, shown, c->getSnapshot().selected);
    scene::OffscreenRenderer renderer(1280, 720);
    const auto& t = d->trials[shown];
    const size_t frames = std::min<size_t>(t.mbFull.samples, 300);
    clock.restart();
    for (size_t k = 0; k < frames; ++k) {
        auto rgb = renderer.render(scene::makeTrialScene(view, t.mbFull.timeAt(k)),
                                   scene::CameraPreset::Oblique);
        if (!rgb) {
            std::fprintf(stderr, "%s\n", rgb.error().str().c_str());
            return 1;
        }
    }
    std::printf("offscreen playback at 1280x720: %.1f frames/s (aim >= 30)\n",
                static_cast<double>(frames) / (clock.elapsed() / 1000.0));
    c->applyEdits(original, QStringLiteral("benchmark")); // the user's own methods again
    return 0;
}

} // namespace kinframe::app
