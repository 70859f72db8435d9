#include "MainWindow.h"

#include "kinframe/geometry/methods.h"
#include "kinframe/version.h"
#include "kinframe/widgets/VtkView.h"

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSlider>
#include <QStatusBar>
#include <QStyle>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace kinframe::app {

namespace {
const char* const kSegments[] = {"head",    "chest",   "abdomen",   "R_arm",   "R_forearm", "R_thigh",
                                 "R_leg",   "L_arm",   "L_forearm", "L_thigh", "L_leg"};

QLabel* makePlaceholder(const QString& text) {
    auto* l = new QLabel(text);
    l->setAlignment(Qt::AlignCenter);
    l->setWordWrap(true);
    l->setEnabled(false);
    return l;
}
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    setWindowTitle(QStringLiteral("KinFrame"));
    setObjectName(QStringLiteral("KinFrameMainWindow"));
    setCentralWidget(buildCentre());
    buildDocks();
    buildMenus();
    statusBar()->showMessage(tr("No session open. File ▸ Open session… to start."));
    resize(1400, 900);
}

QWidget* MainWindow::buildCentre() {
    auto* centre = new QWidget;
    auto* layout = new QVBoxLayout(centre);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    m_view = new widgets::VtkView;
    m_view->setContent(scene::SceneContent{});
    m_view->setMinimumSize(320, 240);
    layout->addWidget(m_view, 1);

    // Timeline bar: play/pause, frame slider, time and % of movement.
    auto* bar = new QWidget;
    bar->setObjectName(QStringLiteral("timeline"));
    auto* row = new QHBoxLayout(bar);
    row->setContentsMargins(6, 4, 6, 4);
    m_play = new QToolButton;
    m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
    m_play->setToolTip(tr("Play / pause (Space)"));
    m_play->setEnabled(false);
    m_slider = new QSlider(Qt::Horizontal);
    m_slider->setRange(0, 0);
    m_slider->setEnabled(false);
    m_timeLabel = new QLabel(QStringLiteral("0.00 s · 0 %"));
    m_timeLabel->setMinimumWidth(110);
    row->addWidget(m_play);
    row->addWidget(m_slider, 1);
    row->addWidget(m_timeLabel);
    layout->addWidget(bar);
    return centre;
}

void MainWindow::buildDocks() {
    setDockNestingEnabled(true);
    auto* treeDock = new QDockWidget(tr("Session"), this);
    treeDock->setObjectName(QStringLiteral("sessionDock"));
    m_sessionTree = new QTreeWidget;
    m_sessionTree->setHeaderLabels({tr("Subject / movement / trial"), tr("Events"), tr("Kinect")});
    m_sessionTree->header()->setStretchLastSection(false);
    m_sessionTree->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    treeDock->setWidget(m_sessionTree);
    addDockWidget(Qt::LeftDockWidgetArea, treeDock);

    auto* methodsDock = new QDockWidget(tr("Methods"), this);
    methodsDock->setObjectName(QStringLiteral("methodsDock"));
    m_methods = new QTableWidget(static_cast<int>(std::size(kSegments)), 3);
    m_methods->setHorizontalHeaderLabels({tr("Method"), tr("Align"), tr("Branch")});
    m_methods->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    QStringList methods;
    for (Method m : kAllMethods) {
        methods << QString::fromLatin1(toString(m).data(), static_cast<int>(toString(m).size()));
    }
    for (int r = 0; r < m_methods->rowCount(); ++r) {
        m_methods->setVerticalHeaderItem(r, new QTableWidgetItem(QString::fromLatin1(kSegments[r])));
        auto* method = new QComboBox;
        method->addItems(methods);
        auto* align = new QComboBox;
        align->addItems({QStringLiteral("off"), QStringLiteral("quadrant"), QStringLiteral("static")});
        auto* branch = new QComboBox;
        branch->addItems({QStringLiteral("exact"), QStringLiteral("thesis"), QStringLiteral("none")});
        m_methods->setCellWidget(r, 0, method);
        m_methods->setCellWidget(r, 1, align);
        m_methods->setCellWidget(r, 2, branch);
    }
    m_methods->setEnabled(false);
    methodsDock->setWidget(m_methods);
    addDockWidget(Qt::RightDockWidgetArea, methodsDock);

    auto* tabsDock = new QDockWidget(tr("Analysis"), this);
    tabsDock->setObjectName(QStringLiteral("analysisDock"));
    m_tabs = new QTabWidget;
    m_tabs->addTab(makePlaceholder(tr("Synchronisation: open a session and select a trial.")),
                   tr("Sync"));
    m_tabs->addTab(makePlaceholder(tr("Angles: mean ± SD curves appear here.")), tr("Angles"));
    m_tabs->addTab(makePlaceholder(tr("Statistics: Pearson r and RMSE per method and axis.")),
                   tr("Statistics"));
    m_tabs->addTab(makePlaceholder(tr("Quality: gaps, untracked joints, ill-conditioned frames.")),
                   tr("Quality"));
    m_tabs->setMinimumHeight(180);
    tabsDock->setWidget(m_tabs);
    addDockWidget(Qt::BottomDockWidgetArea, tabsDock);
    resizeDocks({treeDock, methodsDock}, {260, 320}, Qt::Horizontal);
    resizeDocks({tabsDock}, {260}, Qt::Vertical);
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(tr("&Open session…"));
    open->setShortcut(QKeySequence::Open);
    connect(open, &QAction::triggered, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Open session folder"));
        if (!dir.isEmpty()) {
            openSession(dir);
        }
    });
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"));
    quit->setShortcut(QKeySequence::Quit);
    connect(quit, &QAction::triggered, this, &QWidget::close);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    const std::pair<QString, scene::CameraPreset> presets[] = {
        {tr("Front (1)"), scene::CameraPreset::Front},
        {tr("Side (2)"), scene::CameraPreset::Side},
        {tr("Top (3)"), scene::CameraPreset::Top},
        {tr("Oblique (0)"), scene::CameraPreset::Oblique}};
    for (const auto& [name, preset] : presets) {
        const scene::CameraPreset p = preset;
        connect(view->addAction(name), &QAction::triggered, this,
                [this, p] { m_view->setCameraPreset(p); });
    }
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    connect(help->addAction(tr("&About KinFrame")), &QAction::triggered, this, [this] {
        QMessageBox::about(this, tr("About KinFrame"),
                           tr("KinFrame %1\nKinect segment frames against a marker-based "
                              "reference.")
                               .arg(QString::fromLatin1(kVersion)));
    });
}

void MainWindow::openSession(const QString& path) {
    QFileInfo info(path);
    if (!info.exists()) {
        statusBar()->showMessage(tr("Session not found: %1").arg(path));
        return;
    }
    m_sessionPath = info.isDir() ? info.absoluteFilePath() : info.absolutePath();
    setWindowTitle(tr("KinFrame — %1").arg(QFileInfo(m_sessionPath).fileName()));
    statusBar()->showMessage(tr("Session folder: %1").arg(m_sessionPath));
}

}  // namespace kinframe::app
