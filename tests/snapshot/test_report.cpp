// The PDF report (label widgets): written by core's analysis through the panels' code, its
// pages converted with pdftoppm (poppler-utils), the page count checked and every figure region
// checked for what it must show; blanking a figure in a page image must fail that check.

#include "SessionController.h"
#include "Views.h"
#include "gui_test_support.h"
#include "kinframe/io/session.h"
#include "kinframe/pipeline/analysis.h"
#include "kinframe/pipeline/session_data.h"
#include "kinframe/sim/simulator.h"
#include "kinframe/widgets/Report.h"
#include "simulated.h"

#include <opencv2/imgcodecs.hpp>

#include <QSignalSpy>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>

using namespace kinframe;
namespace fs = std::filesystem;

namespace {

const std::string kTemp = KINFRAME_TEST_TEMP;

std::string run(const std::string& cmd) {
    std::string out;
    FILE* p = popen(("{ " + cmd + "; } 2>&1").c_str(), "r");
    if (p == nullptr) {
        return out;
    }
    char buf[4096];
    size_t n = 0;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) {
        out.append(buf, n);
    }
    pclose(p);
    return out;
}

struct Processed {
    std::shared_ptr<const pipeline::SessionData> data;
    std::unique_ptr<pipeline::Analysis> analysis;
    io::Edits edits;
};

// Four subjects, two movements, two repetitions: a cover page and two movement pages.
Processed processSession(std::string& dir) {
    sim::SimulationOptions o;
    o.subjects = 4;
    o.repetitions = 2;
    o.seed = 9;
    o.movements = {"elbow_flexion", "knee_flexion"};
    o.name = "report";
    dir = kTemp + "/report/session";
    Processed p;
    if (!test::simulateOnce(o, dir)) {
        return p;
    }
    auto session = io::loadSession(dir);
    EXPECT_TRUE(session.ok());
    auto prepared =
        pipeline::prepareSession(*session, p.edits, pipeline::makeProcessingOptions(p.edits));
    EXPECT_TRUE(prepared.ok()) << prepared.error().str();
    p.data = std::make_shared<const pipeline::SessionData>(std::move(*prepared));
    p.analysis = std::make_unique<pipeline::Analysis>(p.data);
    p.analysis->recompute(pipeline::makeAnalysisSettings(p.data->model, p.edits));
    return p;
}

// What a figure region must show: plots their coloured curves, tables and text dark glyphs.
// Empty when it does; else what is missing. The page image is at 144 dpi: 2 pixels a point.
constexpr double kPixelsPerPoint = 2.0;

cv::Rect toPixels(const QRectF& r) {
    return {static_cast<int>(r.x() * kPixelsPerPoint), static_cast<int>(r.y() * kPixelsPerPoint),
            static_cast<int>(r.width() * kPixelsPerPoint),
            static_cast<int>(r.height() * kPixelsPerPoint)};
}

std::string checkFigure(const cv::Mat& page, const widgets::ReportFigure& f) {
    const cv::Rect r = toPixels(f.rect);
    const cv::Rect inside = r & cv::Rect(0, 0, page.cols, page.rows);
    if (inside.area() < 400) {
        return f.name.toStdString() + ": region off the page";
    }
    size_t coloured = 0, dark = 0;
    for (int y = inside.y; y < inside.y + inside.height; ++y) {
        for (int x = inside.x; x < inside.x + inside.width; ++x) {
            const auto& p = page.at<cv::Vec3b>(y, x);
            const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
            coloured += hi - lo > 60 ? 1 : 0;
            dark += hi < 100 ? 1 : 0;
        }
    }
    const double area = inside.area();
    const bool plot = f.name.startsWith(QStringLiteral("angles")) ||
                      f.name == QStringLiteral("geodesic error") ||
                      f.name == QStringLiteral("agreement");
    if (plot && coloured / area < 0.004) {
        return f.name.toStdString() + ": no curve drawn (" + std::to_string(coloured) +
               " coloured pixels)";
    }
    if (dark / area < (plot ? 0.002 : 0.01)) {
        return f.name.toStdString() + ": no text drawn (" + std::to_string(dark) + " dark pixels)";
    }
    return {};
}

} // namespace

TEST(Report, PagesAndEveryFigureAreDrawn) {
    std::string dir;
    const Processed p = processSession(dir);
    ASSERT_NE(p.analysis, nullptr);
    const std::string pdf = kTemp + "/report/report.pdf";
    fs::remove(pdf);
    widgets::ReportOptions o;
    o.out = pdf;
    int calls = 0;
    const auto figures = widgets::writeReport(*p.data, p.analysis->getTables(),
                                              widgets::makeAnalysisAngleSource(*p.analysis),
                                              p.edits, o, [&calls](int, int total) {
                                                  EXPECT_EQ(total, 3);
                                                  ++calls;
                                                  return true;
                                              });
    ASSERT_TRUE(figures.ok()) << figures.error().str();
    EXPECT_EQ(calls, 3);
    // Page 1: session/settings and recommendation; then per movement six figures.
    ASSERT_EQ(figures->size(), 2u + 2u * 6u);
    EXPECT_NE(run("pdfinfo '" + pdf + "'").find("Pages:           3"), std::string::npos)
        << run("pdfinfo '" + pdf + "'");
    const std::string prefix = kTemp + "/report/page";
    run("rm -f " + prefix + "-*.png; pdftoppm -r 144 -png '" + pdf + "' " + prefix);
    std::vector<cv::Mat> pages;
    for (int i = 1; i <= 3; ++i) {
        pages.push_back(cv::imread(prefix + "-" + std::to_string(i) + ".png", cv::IMREAD_COLOR));
        ASSERT_FALSE(pages.back().empty()) << "page " << i << " not converted";
        EXPECT_NEAR(pages.back().cols, 595 * kPixelsPerPoint, 2);
    }
    for (const auto& f : *figures) {
        EXPECT_EQ(checkFigure(pages[static_cast<size_t>(f.page)], f), "") << "page " << f.page + 1;
    }
    // The check is not blind: any one figure blanked fails it.
    for (const auto& f : *figures) {
        cv::Mat blank = pages[static_cast<size_t>(f.page)].clone();
        const cv::Rect r = toPixels(f.rect) & cv::Rect(0, 0, blank.cols, blank.rows);
        blank(r).setTo(cv::Scalar(255, 255, 255));
        EXPECT_NE(checkFigure(blank, f), "") << f.name.toStdString();
    }
}

TEST(Report, CliWritesOneMovementForOneSubjectAndRefusesUnknownOnes) {
    std::string dir;
    const Processed p = processSession(dir);
    ASSERT_NE(p.analysis, nullptr);
    const std::string pdf = kTemp + "/report/knee_s02.pdf";
    fs::remove(pdf);
    const std::string cli = std::string("\"") + KINFRAME_CLI_EXE + "\" report '" + dir + "'";
    const std::string out =
        run(cli + " --subject S02 --movement knee_flexion --out '" + pdf + "'; echo exit=$?");
    EXPECT_NE(out.find("wrote " + pdf + " (2 pages)"), std::string::npos) << out;
    EXPECT_NE(out.find("exit=0"), std::string::npos) << out;
    EXPECT_NE(run("pdfinfo '" + pdf + "'").find("Pages:           2"), std::string::npos);
    const std::string bad =
        run(cli + " --subject S09 --out '" + kTemp + "/report/x.pdf'" + "; echo exit=$?");
    EXPECT_NE(bad.find("no subject S09"), std::string::npos) << bad;
    EXPECT_NE(bad.find("exit=1"), std::string::npos) << bad;
    EXPECT_FALSE(fs::exists(kTemp + "/report/x.pdf"));
}

// What File ▸ Export report does: the report from the window's controller and its snapshot;
// the same pages and figures as from a batch analysis, and a cancel writes nothing.
TEST(Report, FromTheWindowsControllerAndCancelled) {
    std::string dir;
    const Processed p = processSession(dir);
    ASSERT_NE(p.analysis, nullptr);
    app::SessionController c;
    QSignalSpy loaded(&c, SIGNAL(loaded()));
    c.open(QString::fromStdString(dir));
    ASSERT_TRUE(loaded.wait(120000));
    widgets::ReportOptions o;
    o.out = kTemp + "/report/from_window.pdf";
    fs::remove(o.out);
    const auto figures = widgets::writeReport(*c.getData(), *c.getSnapshot().tables,
                                              app::makeAngleSource(c), c.getEdits(), o);
    ASSERT_TRUE(figures.ok()) << figures.error().str();
    const std::string prefix = kTemp + "/report/window";
    run("rm -f " + prefix + "-*.png; pdftoppm -r 144 -png '" + o.out + "' " + prefix);
    for (const auto& f : *figures) {
        const cv::Mat page = cv::imread(prefix + "-" + std::to_string(f.page + 1) + ".png");
        ASSERT_FALSE(page.empty());
        EXPECT_EQ(checkFigure(page, f), "") << "page " << f.page + 1;
    }
    o.out = kTemp + "/report/cancelled.pdf";
    fs::remove(o.out);
    const auto cancelled =
        widgets::writeReport(*c.getData(), *c.getSnapshot().tables, app::makeAngleSource(c),
                             c.getEdits(), o, [](int page, int) { return page < 2; });
    EXPECT_FALSE(cancelled.ok());
    EXPECT_FALSE(fs::exists(o.out));
}

int main(int argc, char** argv) {
    return kinframe::test::runGuiTests(argc, argv);
}
