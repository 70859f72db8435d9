#include "Render.h"

#include "MainWindow.h"
#include "kinframe/scene/trial_scene.h"
#include "kinframe/widgets/CurvePlot.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QPainter>
#include <QSvgGenerator>
#include <QTimer>

#include <cstdio>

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
    MainWindow w;
    w.resize(1400, 900);
    w.show();
    QElapsedTimer clock;
    clock.start();
    w.openSession(session);
    if (!waitLoaded(*w.getController())) {
        return 1;
    }
    const double loadedS = clock.elapsed() / 1000.0;
    QApplication::processEvents(); // the window's own handlers draw the first trial
    w.repaint();
    const double openS = clock.elapsed() / 1000.0;
    std::printf("open to first rendered frame: %.2f s (aim < 2 s; loading and analysis %.2f s, "
                "drawing %.2f s)\n",
                openS, loadedS, openS - loadedS);

    // Method change to updated plots: analysisUpdated() runs the window's refresh first.
    auto* c = w.getController();
    double best = 1e9;
    for (int i = 0; i < 4; ++i) {
        io::Edits e = c->getEdits();
        e.methods["R_forearm"] = {i % 2 == 0 ? Method::EB : Method::TP, AlignMode::Off,
                                  BranchMode::Exact};
        QEventLoop loop;
        QObject::connect(c, &SessionController::analysisUpdated, &loop, &QEventLoop::quit);
        clock.restart();
        c->applyEdits(e, QStringLiteral("benchmark"));
        loop.exec();
        QApplication::processEvents();
        best = std::min(best, clock.elapsed() / 1000.0);
    }
    std::printf("method change to updated plots: %.0f ms (best of 4; aim < 200 ms)\n",
                best * 1000.0);

    // Offscreen playback at 1280×720.
    const auto* d = c->getData();
    const auto view = scene::makeTrialView(*d, 0, c->getSnapshot().selected);
    scene::OffscreenRenderer renderer(1280, 720);
    const auto& t = d->trials.front();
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
    io::Edits restore = c->getEdits();
    restore.methods.erase("R_forearm");
    c->applyEdits(restore, QStringLiteral("benchmark"));
    return 0;
}

} // namespace kinframe::app
