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
#include "real_samples.h"
#include "simulated.h"

#include <opencv2/imgcodecs.hpp>

#include <QSignalSpy>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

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
    // The statistics table is whole: its region's text (pdftotext over the figure's rectangle,
    // in points) names every method row down to "selected", the last.
    int tables = 0;
    for (const auto& f : *figures) {
        if (f.name != QStringLiteral("statistics table")) {
            continue;
        }
        ++tables;
        const std::string page = std::to_string(f.page + 1);
        const std::string text =
            run("pdftotext -r 72 -f " + page + " -l " + page + " -x " +
                std::to_string(static_cast<int>(f.rect.x())) + " -y " +
                std::to_string(static_cast<int>(f.rect.y())) + " -W " +
                std::to_string(static_cast<int>(f.rect.width()) + 1) + " -H " +
                std::to_string(static_cast<int>(f.rect.height()) + 1) + " '" + pdf + "' -");
        for (const char* row : {"TP", "PW", "selected"}) {
            EXPECT_NE(text.find(std::string("\n") + row), std::string::npos)
                << "page " << page << ": no row " << row << " in\n"
                << text;
        }
    }
    EXPECT_EQ(tables, 2);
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

namespace {

struct Recommended {
    std::string segment, joint, method, r, rmse, geo; // as printed: r to 3 decimals, ° to 1
};

std::string fixedText(const std::string& csvValue, int decimals) {
    return QString::number(std::stod(csvValue), 'f', decimals).toStdString();
}

// The recommended rows of a ranking.csv (their r, RMSE, geodesic at the report's precision).
std::vector<Recommended> readRecommended(const std::string& path) {
    std::vector<Recommended> out;
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "segment,joint,movement,method,r_mean,rmse_mean,geo_mean,rank_r,rank_rmse,"
                    "rank_geo,rank,score_deg,bootstrap_wins,recommended,note");
    while (std::getline(in, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string x; f.size() < 14 && std::getline(ss, x, ',');) {
            f.push_back(x);
        }
        // A root of the chain (pelvis, thorax) has no joint of its own and no movement rows.
        if (f.size() == 14 && f[13] == "yes" && !f[1].empty() && !f[4].empty()) {
            out.push_back(
                {f[0], f[1], f[3], fixedText(f[4], 3), fixedText(f[5], 1), fixedText(f[6], 1)});
        }
    }
    return out;
}

// One session through `kinframe-cli process` (ranking.csv), `kinframe-cli report` (page 1, read
// back with pdftotext) and the Statistics tab of an analysis of the same session and edits:
// every recommendation must read the same in all three.
void expectTheSameRecommendation(const std::string& session, const std::string& work) {
    const std::string cli = KINFRAME_CLI_EXE;
    const std::string out = work + "/out", pdf = work + "/report.pdf";
    fs::remove_all(out);
    fs::remove(pdf);
    const std::string ok = " > /dev/null 2>&1; echo $?";
    EXPECT_EQ(run("'" + cli + "' process '" + session + "' --out '" + out + "' --quiet" + ok),
              "0\n");
    EXPECT_EQ(run("'" + cli + "' report '" + session + "' --out '" + pdf + "' --quiet" + ok),
              "0\n");
    const auto recommended = readRecommended(out + "/ranking.csv");
    ASSERT_FALSE(recommended.empty()) << session;
    const std::string page1 = run("pdftotext -l 1 -layout '" + pdf + "' -");
    auto loaded = io::loadSession(session);
    ASSERT_TRUE(loaded.ok()) << loaded.error().str();
    auto edits = io::loadEdits(loaded->getEditsPath());
    ASSERT_TRUE(edits.ok()) << edits.error().str();
    auto prepared =
        pipeline::prepareSession(*loaded, *edits, pipeline::makeProcessingOptions(*edits));
    ASSERT_TRUE(prepared.ok()) << prepared.error().str();
    const auto data = std::make_shared<const pipeline::SessionData>(std::move(*prepared));
    pipeline::Analysis analysis(data);
    analysis.recompute(pipeline::makeAnalysisSettings(data->model, *edits));
    widgets::StatsPanel panel;
    for (const Recommended& r : recommended) {
        // The report: one table row with the segment, joint, method and the three scores.
        bool inReport = false;
        std::stringstream lines(page1);
        for (std::string l; std::getline(lines, l);) {
            const size_t a = l.find(r.segment + " ");
            const size_t b = l.find(" " + r.joint + " ", a == std::string::npos ? 0 : a);
            const size_t c = l.find(" " + r.method + " ", b == std::string::npos ? 0 : b);
            const size_t d = l.find(" " + r.r + " ", c == std::string::npos ? 0 : c);
            const size_t e = l.find(" " + r.rmse + " ", d == std::string::npos ? 0 : d);
            const size_t g = l.find(" " + r.geo, e == std::string::npos ? 0 : e);
            inReport = inReport || (a != std::string::npos && b != std::string::npos &&
                                    c != std::string::npos && d != std::string::npos &&
                                    e != std::string::npos && g != std::string::npos);
        }
        EXPECT_TRUE(inReport) << r.segment << " " << r.method << " " << r.r << " " << r.rmse << " "
                              << r.geo << " not on page 1:\n"
                              << page1;
        // The Statistics tab of a trial whose movement analyses the joint.
        const auto joint = data->model.findJoint(r.joint);
        ASSERT_TRUE(joint);
        std::optional<size_t> trial;
        for (size_t i = 0; i < data->trials.size() && !trial; ++i) {
            const auto& mv = data->movements[static_cast<size_t>(data->trials[i].movementIndex)];
            if (mv.analyses(r.joint)) {
                trial = i;
            }
        }
        ASSERT_TRUE(trial) << r.joint;
        panel.show(*data, analysis.getTables(), *trial, *joint);
        const std::string tab = panel.getRecommendation().toStdString();
        for (const std::string& want :
             {r.segment + ": " + r.method, "r " + r.r, "RMSE " + r.rmse, "geodesic " + r.geo}) {
            EXPECT_NE(tab.find(want), std::string::npos) << want << " not in: " << tab;
        }
    }
}

} // namespace

TEST(Report, TheRecommendationReadsTheSameInRankingCsvTheReportAndTheStatisticsTab) {
    std::string dir;
    (void)processSession(dir); // the simulated session of the report tests
    expectTheSameRecommendation(dir, kTemp + "/same_numbers_sim");
    // A real one: the KERAAL ELK pair as `import keraal` makes it.
    const std::string keraal = test::sample("keraal");
    REQUIRE_SAMPLE(keraal);
    const std::string work = kTemp + "/same_numbers_elk";
    fs::remove_all(work);
    fs::create_directories(work + "/in");
    for (const auto& e : fs::directory_iterator(keraal)) {
        fs::copy_file(e.path(), work + "/in/" + e.path().filename().string());
    }
    EXPECT_EQ(run("'" + std::string(KINFRAME_CLI_EXE) + "' import keraal '" + work +
                  "/in' --out '" + work + "/session' > /dev/null"),
              "");
    expectTheSameRecommendation(work + "/session", work);
}

// The report reads whole: no header split mid-word ("recommen ded"), every axis plot's legend
// names the selected methods (the ξ and η plots had lost their entry to a cut legend), no word
// runs past the right margin, and the agreement table's note cells do not repeat.
TEST(Report, TheWordsAreWholeTheLegendsCompleteAndInsideTheMargins) {
    std::string dir;
    const Processed p = processSession(dir);
    ASSERT_NE(p.analysis, nullptr);
    const std::string pdf = kTemp + "/report/words.pdf";
    widgets::ReportOptions o;
    o.out = pdf;
    ASSERT_TRUE(widgets::writeReport(*p.data, p.analysis->getTables(),
                                     widgets::makeAnalysisAngleSource(*p.analysis), p.edits, o, {})
                    .ok());
    std::string page1 = run("pdftotext -f 1 -l 1 -raw '" + pdf + "' -");
    EXPECT_NE(page1.find("recommended"), std::string::npos) << page1;
    EXPECT_EQ(page1.find("recommen\n"), std::string::npos) << page1;
    // The settings name the learned model (none here; its file name once set).
    EXPECT_NE(page1.find("Learned model (LM) none"), std::string::npos) << page1;
    io::Edits withModel = p.edits;
    withModel.settings.learnedModel = "/somewhere/lm_cohort.json";
    ASSERT_TRUE(widgets::writeReport(*p.data, p.analysis->getTables(),
                                     widgets::makeAnalysisAngleSource(*p.analysis), withModel, o,
                                     {})
                    .ok());
    EXPECT_NE(run("pdftotext -f 1 -l 1 -raw '" + pdf + "' -").find("lm_cohort.json"),
              std::string::npos);
    ASSERT_TRUE(widgets::writeReport(*p.data, p.analysis->getTables(),
                                     widgets::makeAnalysisAngleSource(*p.analysis), p.edits, o, {})
                    .ok());
    // Page 2 (elbow flexion): the three axis plots, the geodesic plot and the agreement's
    // legends each name "selected (TP)", the segments' method.
    const std::string page2 = run("pdftotext -f 2 -l 2 -raw '" + pdf + "' -");
    size_t named = 0;
    for (size_t at = page2.find("selected (TP)"); at != std::string::npos;
         at = page2.find("selected (TP)", at + 1)) {
        ++named;
    }
    EXPECT_GE(named, 5u) << page2;
    // Every word inside the page's margins (36 pt each side), on every page.
    const std::string boxes = run("pdftotext -bbox '" + pdf + "' -");
    size_t words = 0;
    for (size_t at = boxes.find("xMax=\""); at != std::string::npos;
         at = boxes.find("xMax=\"", at + 1)) {
        const double xMax = std::stod(boxes.substr(at + 6, 16));
        const size_t end = boxes.find("</word>", at);
        const size_t open = boxes.rfind('>', end);
        EXPECT_LE(xMax, 595.0 - 36.0 + 1.0)
            << boxes.substr(open + 1, end - open - 1) << " ends at " << xMax << " pt";
        ++words;
    }
    EXPECT_GT(words, 200u);
}

// A movement page per joint the movement analyses: the KERAAL ELK movement analyses four, and
// each has its own page with its name in the title (a movement page showed only its first).
TEST(Report, EveryAnalysedJointHasItsPage) {
    const std::string keraal = test::sample("keraal");
    REQUIRE_SAMPLE(keraal);
    const std::string work = kTemp + "/every_joint_elk";
    fs::remove_all(work);
    fs::create_directories(work + "/in");
    for (const auto& e : fs::directory_iterator(keraal)) {
        fs::copy_file(e.path(), work + "/in/" + e.path().filename().string());
    }
    const std::string cli = KINFRAME_CLI_EXE;
    ASSERT_EQ(run("'" + cli + "' import keraal '" + work + "/in' --out '" + work +
                  "/session' > /dev/null 2>&1; echo $?"),
              "0\n");
    auto loaded = io::loadSession(work + "/session");
    ASSERT_TRUE(loaded.ok()) << loaded.error().str();
    ASSERT_EQ(loaded->movements.size(), 1u);
    const auto& joints = loaded->movements.front().joints;
    ASSERT_GE(joints.size(), 2u);
    const std::string pdf = work + "/report.pdf";
    ASSERT_EQ(run("'" + cli + "' report '" + work + "/session' --out '" + pdf +
                  "' --quiet > /dev/null 2>&1; echo $?"),
              "0\n");
    EXPECT_NE(
        run("pdfinfo '" + pdf + "'").find("Pages:           " + std::to_string(1 + joints.size())),
        std::string::npos)
        << run("pdfinfo '" + pdf + "'");
    for (size_t i = 0; i < joints.size(); ++i) {
        const std::string page = run("pdftotext -f " + std::to_string(i + 2) + " -l " +
                                     std::to_string(i + 2) + " -raw '" + pdf + "' -");
        EXPECT_NE(page.find(joints[i]), std::string::npos) << joints[i] << ":\n" << page;
    }
}
