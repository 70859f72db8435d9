// kinframe: the desktop program.

#include "MainWindow.h"
#include "Playback.h"
#include "Render.h"
#include "allocator.h"
#include "kinframe/util/allocator.h"
#include "kinframe/version.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QSurfaceFormat>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

// An exception thrown by an event handler ends up here, not in std::terminate: the user sees
// what went wrong and the program carries on (their edits are already saved).
class GuardedApplication : public QApplication {
  public:
    using QApplication::QApplication;
    bool notify(QObject* receiver, QEvent* event) override {
        try {
            return QApplication::notify(receiver, event);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "kinframe: unexpected error: %s\n", e.what());
        } catch (...) {
            std::fprintf(stderr, "kinframe: unexpected error\n");
        }
        return false;
    }
};

// The window's command line (also for --help without a display).
struct GuiOptions {
    QCommandLineOption smoke{QStringLiteral("smoke-test"),
                             QStringLiteral("Open the window, render, save a screenshot of the "
                                            "whole window to OUT.png and exit."),
                             QStringLiteral("OUT.png")};
    QCommandLineOption size{QStringLiteral("size"),
                            QStringLiteral("Window size WxH (default 1400x900)."),
                            QStringLiteral("WxH")};
    QCommandLineOption tab{QStringLiteral("tab"),
                           QStringLiteral("Bottom tab to show: Sync, Angles, Statistics, Quality."),
                           QStringLiteral("NAME")};
    QCommandLineOption trial{QStringLiteral("trial"),
                             QStringLiteral("Trial to select (0-based index)."),
                             QStringLiteral("N")};
    QCommandLineOption percent{
        QStringLiteral("percent"),
        QStringLiteral("Playback (and time cursor) at P % of the trial's movement."),
        QStringLiteral("P")};
    QCommandLineOption bench{
        QStringLiteral("benchmark"),
        QStringLiteral(
            "Print the GUI's timings on SESSION (open, method change, playback) and exit.")};
};

GuiOptions addGuiOptions(QCommandLineParser& parser) {
    GuiOptions o;
    parser.setApplicationDescription(QStringLiteral(
        "KinFrame: Kinect segment frames and joint angles against a marker-based reference."));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addOption(o.bench);
    parser.addOption(o.smoke);
    parser.addOption(o.size);
    parser.addOption(o.tab);
    parser.addOption(o.trial);
    parser.addOption(o.percent);
    parser.addPositionalArgument(QStringLiteral("SESSION"),
                                 QStringLiteral("Session folder to open."),
                                 QStringLiteral("[SESSION]"));
    return o;
}

// --help and --version need no window: answered by a core application, so that they work
// without a display (a QApplication aborts there).
bool asksForHelpOrVersion(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help" || a == "--help-all" || a == "-v" || a == "--version") {
            return true;
        }
    }
    return false;
}

int runGui(int argc, char** argv) {
    if (asksForHelpOrVersion(argc, argv)) {
        QCoreApplication core(argc, argv);
        QCoreApplication::setApplicationName(QStringLiteral("kinframe"));
        QCoreApplication::setApplicationVersion(QString::fromLatin1(kinframe::kVersion));
        QCommandLineParser parser;
        addGuiOptions(parser);
        parser.process(core); // prints and exits
        return 0;
    }
    const char* platform = std::getenv("QT_QPA_PLATFORM");
    if (std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr &&
        (platform == nullptr || std::string(platform).empty())) {
        std::fprintf(stderr, "kinframe: no display to open a window on (DISPLAY is not set); "
                             "run it under xvfb-run -a, or use kinframe-cli\n");
        return 1;
    }
    // VTK needs a core-profile 3.2 context with depth and stencil buffers.
    QSurfaceFormat fmt = QSurfaceFormat::defaultFormat();
    fmt.setRenderableType(QSurfaceFormat::OpenGL);
    fmt.setVersion(3, 2);
    fmt.setProfile(QSurfaceFormat::CoreProfile);
    fmt.setDepthBufferSize(24);
    fmt.setStencilBufferSize(8);
    fmt.setSamples(0);
    QSurfaceFormat::setDefaultFormat(fmt);

    GuardedApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("KinFrame"));
    QApplication::setOrganizationName(QStringLiteral("KinFrame"));
    QApplication::setApplicationVersion(QString::fromLatin1(kinframe::kVersion));

    QCommandLineParser parser;
    const GuiOptions o = addGuiOptions(parser);
    const QCommandLineOption &smoke = o.smoke, &size = o.size, &tab = o.tab, &trial = o.trial,
                             &percent = o.percent, &bench = o.bench;
    parser.process(app);

    if (parser.isSet(bench)) {
        if (parser.positionalArguments().isEmpty()) {
            std::fprintf(stderr, "kinframe: --benchmark needs a SESSION\n");
            return 2;
        }
        std::printf("allocator: %s\n", kinframe::app::describeAllocator().c_str());
        std::fflush(stdout);
        return kinframe::app::runGuiBenchmark(parser.positionalArguments().front());
    }
    kinframe::app::MainWindow window;
    if (parser.isSet(size)) {
        const QStringList wh = parser.value(size).split(QLatin1Char('x'));
        bool okW = false;
        bool okH = false;
        const int w = wh.value(0).toInt(&okW);
        const int h = wh.value(1).toInt(&okH);
        if (wh.size() != 2 || !okW || !okH || w < 200 || h < 200) {
            std::fprintf(stderr, "kinframe: --size expects WxH with both at least 200, found %s\n",
                         qPrintable(parser.value(size)));
            return 2;
        }
        window.resize(w, h);
    }
    const QStringList args = parser.positionalArguments();
    if (!args.isEmpty()) {
        window.openSession(args.front());
    }
    window.show();

    if (parser.isSet(tab)) {
        window.showTab(parser.value(tab));
    }
    if (parser.isSet(smoke)) {
        const QString out = parser.value(smoke);
        const int trialIndex = parser.value(trial).toInt();
        const double pct = parser.isSet(percent) ? parser.value(percent).toDouble() : NAN;
        auto shoot = [&window, out] {
            QTimer::singleShot(700, &window, [&window, out] {
                const QPixmap shot = window.grab();
                const bool saved = shot.save(out, "PNG");
                if (!saved) {
                    std::fprintf(stderr, "kinframe: could not write %s\n", qPrintable(out));
                }
                QApplication::exit(saved ? 0 : 1);
            });
        };
        if (args.isEmpty()) {
            shoot();
        } else {
            auto* c = window.getController();
            // Once loaded and every method row computed in the background (a cold open computes
            // them after loaded()): the trial, the playback at the percent, then the picture.
            auto* idle = new QTimer(&window);
            idle->setInterval(100);
            QObject::connect(
                idle, &QTimer::timeout, &window, [&window, c, idle, trialIndex, pct, shoot] {
                    if (c->isBusy() || c->getData() == nullptr) {
                        return;
                    }
                    idle->stop();
                    window.selectTrial(trialIndex);
                    const auto* d = c->getData();
                    if (std::isfinite(pct) && trialIndex >= 0 &&
                        static_cast<size_t>(trialIndex) < d->trials.size()) {
                        window.getPlayback()->setTime(
                            d->trials[static_cast<size_t>(trialIndex)].mbEvents.atPercent(pct));
                    }
                    shoot();
                });
            QObject::connect(c, &kinframe::app::SessionController::loaded, idle,
                             qOverload<>(&QTimer::start));
            QObject::connect(c, &kinframe::app::SessionController::failed, &window,
                             [](const QString& msg) {
                                 std::fprintf(stderr, "kinframe: %s\n", qPrintable(msg));
                                 QApplication::exit(1);
                             });
        }
    }
    return QApplication::exec();
}

} // namespace

// No exception ever escapes: an unexpected one ends with a message and exit 1, never a signal.
int main(int argc, char** argv) {
    kinframe::tuneAllocator();
    try {
        return runGui(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kinframe: unexpected error: %s\n", e.what());
    } catch (...) {
        std::fprintf(stderr, "kinframe: unexpected error\n");
    }
    return 1;
}
