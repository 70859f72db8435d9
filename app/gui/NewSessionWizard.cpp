#include "NewSessionWizard.h"

#include "kinframe/model/movements.h"
#include "kinframe/widgets/VtkView.h"

#include <QApplication>
#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>

namespace kinframe::app {

namespace {

QString qs(const std::string& s) {
    return QString::fromStdString(s);
}

enum TrialColumn {
    ColSubject,
    ColMovement,
    ColRepetition,
    ColStatic,
    ColExcluded,
    ColMb,
    ColKinect
};

QTableWidgetItem* makeReadOnly(const QString& text) {
    auto* it = new QTableWidgetItem(text);
    it->setFlags(it->flags() & ~Qt::ItemIsEditable);
    return it;
}

// A table of rows without row numbers, its last column stretched.
QTableWidget* makeTable(const QStringList& headers) {
    auto* t = new QTableWidget(0, static_cast<int>(headers.size()));
    t->setHorizontalHeaderLabels(headers);
    t->horizontalHeader()->setStretchLastSection(true);
    t->verticalHeader()->setVisible(false);
    return t;
}

QTableWidgetItem* makeCheck(bool on) {
    auto* it = new QTableWidgetItem;
    it->setFlags((it->flags() | Qt::ItemIsUserCheckable) & ~Qt::ItemIsEditable);
    it->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    return it;
}

} // namespace

/// A page whose steps are the wizard's own functions.
class NewSessionWizard::Page : public QWizardPage {
  public:
    std::function<void()> onInit;
    std::function<bool()> onValidate;
    std::function<bool()> complete;
    void initializePage() override {
        if (onInit) {
            onInit();
        }
    }
    bool validatePage() override { return onValidate ? onValidate() : true; }
    [[nodiscard]] bool isComplete() const override { return complete ? complete() : true; }
    void changed() { emit completeChanged(); }
};

NewSessionWizard::Page* NewSessionWizard::addPage(int id, const QString& title,
                                                  const QString& subTitle) {
    auto* page = new Page;
    page->setTitle(title);
    page->setSubTitle(subTitle);
    setPage(id, page);
    return page;
}

NewSessionWizard::NewSessionWizard(QWidget* parent, const QString& folder) : QWizard(parent) {
    setWindowTitle(tr("New session from folder"));
    setWizardStyle(QWizard::ClassicStyle);
    setOption(QWizard::NoCancelButtonOnLastPage, false);
    setButtonText(QWizard::FinishButton, tr("Create"));
    resize(980, 640);

    // 1. The folder.
    Page* folderPage = addPage(FolderPage, tr("Folder of recordings"),
                               tr("KinFrame looks through the folder and its subfolders, tells MB "
                                  "and Kinect recordings apart by their content and places each by "
                                  "its path."));
    {
        auto* lay = new QVBoxLayout(folderPage);
        auto* row = new QHBoxLayout;
        m_folder = new QLineEdit(folder);
        m_folder->setPlaceholderText(tr("Folder of MB and Kinect recordings"));
        auto* browse = new QPushButton(tr("Browse…"));
        row->addWidget(new QLabel(tr("Folder:")));
        row->addWidget(m_folder, 1);
        row->addWidget(browse);
        lay->addLayout(row);
        auto* prow = new QHBoxLayout;
        m_pattern = new QLineEdit;
        m_pattern->setPlaceholderText(tr("the common layouts, e.g. {subject}/{movement}/"
                                         "{repetition}/{device} or {subject}_{movement}_"
                                         "{repetition}_{device}"));
        prow->addWidget(new QLabel(tr("Path pattern:")));
        prow->addWidget(m_pattern, 1);
        lay->addLayout(prow);
        auto* help = new QLabel(
            tr("Placeholders: {subject}, {movement}, {repetition}, {device} (mb, kinect1, "
               "kinect2, K1, kinect_2 …); * stands for any text within a folder name. Static "
               "trials are recognised by name (static, standing, calib) or, failing that, as the "
               "recording with the least motion."));
        help->setWordWrap(true);
        lay->addWidget(help);
        lay->addStretch(1);
        connect(browse, &QPushButton::clicked, this, [this] {
            const QString d = QFileDialog::getExistingDirectory(this, tr("Folder of recordings"),
                                                                m_folder->text());
            if (!d.isEmpty()) {
                m_folder->setText(d);
            }
        });
        folderPage->complete = [this] { return QFileInfo(m_folder->text()).isDir(); };
        connect(m_folder, &QLineEdit::textChanged, folderPage,
                [folderPage] { folderPage->changed(); });
        folderPage->onValidate = [this] { return scanFolder(); };
    }

    // 2. The trials found.
    Page* trialsPage =
        addPage(TrialsPage, tr("Trials found"),
                tr("Subject, movement and repetition can be edited; tick Static for a "
                   "subject's static trial, Excluded to leave a trial out. A file not placed "
                   "can be assigned to a trial by hand."));
    {
        auto* lay = new QVBoxLayout(trialsPage);
        m_trials = makeTable({tr("Subject"), tr("Movement"), tr("Rep."), tr("Static"),
                              tr("Excluded"), tr("MB"), tr("Kinect")});
        lay->addWidget(m_trials, 3);
        m_trialsNote = new QLabel;
        m_trialsNote->setWordWrap(true);
        lay->addWidget(m_trialsNote);
        lay->addWidget(new QLabel(tr("Not placed:")));
        m_unplaced = new QListWidget;
        lay->addWidget(m_unplaced, 1);
        // A file not placed, placed by hand: the trial it belongs to.
        auto* assign = new QHBoxLayout;
        assign->addWidget(new QLabel(tr("Place the selected file in:")));
        m_assignSubject = new QLineEdit;
        m_assignSubject->setPlaceholderText(tr("subject"));
        assign->addWidget(m_assignSubject);
        m_assignMovement = new QComboBox;
        m_assignMovement->addItem(QStringLiteral("static"));
        if (auto m = loadMovements(getDefaultMovementsPath()); m) {
            for (const auto& mv : *m) {
                m_assignMovement->addItem(qs(mv.id));
            }
        }
        assign->addWidget(m_assignMovement);
        m_assignRepetition = new QSpinBox;
        m_assignRepetition->setRange(1, 999);
        m_assignRepetition->setPrefix(tr("rep. "));
        assign->addWidget(m_assignRepetition);
        m_assignButton = new QPushButton(tr("Assign"));
        assign->addWidget(m_assignButton);
        assign->addStretch(1);
        lay->addLayout(assign);
        connect(m_assignButton, &QPushButton::clicked, this, [this] { assignSelected(); });
        trialsPage->onInit = [this] { fillTrials(); };
        trialsPage->onValidate = [this] { return readTrials(); };
    }

    // 3. The model.
    Page* modelPage =
        addPage(ModelPage, tr("Segment model"),
                tr("How each segment's frame is built from the markers and the Kinect "
                   "joints (resources/models)."));
    {
        auto* lay = new QVBoxLayout(modelPage);
        m_model = new QButtonGroup(this);
        auto* thesis = new QRadioButton(tr("thesis — the seed's segment definitions (METHODS.md "
                                           "§4.1)"));
        auto* isb = new QRadioButton(tr("isb — ISB style: the limbs' medio-lateral axes from the "
                                        "epicondyle and malleolus markers; trunk, head and the "
                                        "Kinect as in thesis"));
        thesis->setObjectName(QStringLiteral("thesis"));
        isb->setObjectName(QStringLiteral("isb"));
        thesis->setChecked(true);
        m_model->addButton(thesis);
        m_model->addButton(isb);
        lay->addWidget(thesis);
        lay->addWidget(isb);
        lay->addStretch(1);
        modelPage->onValidate = [this] {
            const std::string model = m_model->checkedButton()->objectName().toStdString();
            if (model != m_result.model) {
                if (auto st = io::updateInitModel(m_result, model); !st) {
                    QMessageBox::warning(this, windowTitle(), qs(st.error().str()));
                    return false;
                }
                fillMarkers();
            }
            return true;
        };
    }

    // 4. The marker map.
    Page* markersPage =
        addPage(MarkersPage, tr("Marker map"),
                tr("Each model marker and the label of the lab's file it is; the static trial's "
                   "markers on the right, the selected one in orange. A segment whose markers "
                   "are left empty is unavailable (n/a), never computed from other markers."));
    {
        auto* lay = new QVBoxLayout(markersPage);
        auto* split = new QSplitter;
        m_markers = makeTable({tr("Model marker"), tr("File label")});
        m_markers->setSelectionBehavior(QAbstractItemView::SelectRows);
        m_markers->setSelectionMode(QAbstractItemView::SingleSelection);
        split->addWidget(m_markers);
        m_preview = new widgets::VtkView;
        m_preview->setMinimumSize(320, 300);
        split->addWidget(m_preview);
        split->setStretchFactor(1, 1);
        lay->addWidget(split, 1);
        m_markerStatus = new QLabel;
        m_markerStatus->setWordWrap(true);
        lay->addWidget(m_markerStatus);
        connect(m_markers, &QTableWidget::currentCellChanged, this, [this] { updatePreview(); });
        markersPage->onInit = [this] {
            if (m_markers->rowCount() == 0) {
                fillMarkers();
            }
        };
    }

    // 5. Create.
    Page* createPage = addPage(CreatePage, tr("Create the session"), QString());
    {
        auto* lay = new QVBoxLayout(createPage);
        m_summary = new QLabel;
        m_summary->setWordWrap(true);
        m_summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
        lay->addWidget(m_summary);
        m_replace = new QCheckBox(tr("Replace the folder's existing session.json"));
        lay->addWidget(m_replace);
        lay->addStretch(1);
        createPage->onInit = [this] { fillSummary(); };
        createPage->onValidate = [this] { return create(); };
    }
}

bool NewSessionWizard::scanFolder() {
    if (m_scanned == m_folder->text() && !m_result.folder.empty()) {
        return true; // back and forth: the user's edits are kept
    }
    io::InitOptions o;
    o.pattern = m_pattern->text().trimmed().toStdString();
    o.model = m_model != nullptr && m_model->checkedButton() != nullptr
                  ? m_model->checkedButton()->objectName().toStdString()
                  : "thesis";
    QApplication::setOverrideCursor(Qt::WaitCursor);
    auto r = io::scanRecordingsFolder(m_folder->text().toStdString(), o);
    QApplication::restoreOverrideCursor();
    if (!r) {
        QMessageBox::warning(this, windowTitle(), qs(r.error().str()));
        return false;
    }
    if (r->trials.empty()) {
        QMessageBox::warning(this, windowTitle(),
                             tr("No trial could be placed in %1: a trial needs an MB file and a "
                                "Kinect file of one subject, movement and repetition.")
                                 .arg(m_folder->text()));
        return false;
    }
    m_result = std::move(*r);
    m_scanned = m_folder->text();
    m_trials->setRowCount(0);
    m_markers->setRowCount(0);
    return true;
}

void NewSessionWizard::fillTrials() {
    if (m_trials->rowCount() == static_cast<int>(m_result.trials.size())) {
        return; // already filled (Back then Next): the user's edits stay
    }
    m_trials->setRowCount(static_cast<int>(m_result.trials.size()));
    for (int r = 0; r < m_trials->rowCount(); ++r) {
        const io::FoundTrial& t = m_result.trials[static_cast<size_t>(r)];
        m_trials->setItem(r, ColSubject, new QTableWidgetItem(qs(t.subject)));
        m_trials->setItem(r, ColMovement, new QTableWidgetItem(qs(t.movement)));
        m_trials->setItem(
            r, ColRepetition,
            new QTableWidgetItem(t.isStatic ? QString() : QString::number(t.repetition)));
        m_trials->setItem(r, ColStatic, makeCheck(t.isStatic));
        m_trials->setItem(r, ColExcluded, makeCheck(t.excluded));
        m_trials->setItem(r, ColMb, makeReadOnly(qs(t.mb)));
        QStringList k;
        for (const auto& p : t.kinect) {
            k << qs(p);
        }
        auto* kin = makeReadOnly(k.join(QStringLiteral(", ")));
        if (!t.note.empty()) {
            kin->setToolTip(qs(t.note));
        }
        if (!t.angles.empty()) {
            kin->setText(kin->text() + tr(" + angles %1").arg(qs(t.angles)));
        }
        m_trials->setItem(r, ColKinect, kin);
    }
    m_trials->resizeColumnsToContents();
    m_unplaced->clear();
    for (size_t i = 0; i < m_result.files.size(); ++i) {
        const io::FoundFile& f = m_result.files[i];
        if (!f.device.empty() && !f.placed) {
            auto* item = new QListWidgetItem(qs(f.path + " — " + f.reason));
            item->setData(Qt::UserRole, static_cast<qulonglong>(i));
            m_unplaced->addItem(item);
        }
    }
    if (m_unplaced->count() == 0) {
        m_unplaced->addItem(tr("(every recording was placed)"));
    }
    QString note = tr("%1 trial(s) and %2 static trial(s) in %3.")
                       .arg(m_result.countTrials())
                       .arg(m_result.trials.size() - m_result.countTrials())
                       .arg(qs(m_result.folder));
    for (const auto& n : m_result.notes) {
        note += QStringLiteral(" ") + qs(n) + QStringLiteral(".");
    }
    m_trialsNote->setText(note);
}

bool NewSessionWizard::readTrials() {
    std::vector<MovementDef> movements;
    if (auto m = loadMovements(getDefaultMovementsPath()); m) {
        movements = *m;
    }
    for (int r = 0; r < m_trials->rowCount(); ++r) {
        io::FoundTrial& t = m_result.trials[static_cast<size_t>(r)];
        const std::string subject = m_trials->item(r, ColSubject)->text().trimmed().toStdString();
        const bool isStatic = m_trials->item(r, ColStatic)->checkState() == Qt::Checked;
        const std::string typed = m_trials->item(r, ColMovement)->text().trimmed().toStdString();
        const std::string movement = isStatic ? "static" : io::matchMovementName(typed, movements);
        bool repOk = false;
        const int rep = m_trials->item(r, ColRepetition)->text().toInt(&repOk);
        QString problem;
        if (subject.empty()) {
            problem = tr("no subject");
        } else if (movement.empty() || (movement == "static" && !isStatic)) {
            problem = tr("\"%1\" is not a movement (one of resources/movements.json, or tick "
                         "Static)")
                          .arg(qs(typed));
        } else if (!isStatic && (!repOk || rep < 1)) {
            problem = tr("the repetition must be a number from 1");
        } else if (!isStatic && t.kinect.empty()) {
            problem = tr("a movement trial needs a Kinect file");
        } else if (t.mb.empty()) {
            problem = tr("a trial needs an MB file");
        }
        if (!problem.isEmpty()) {
            m_trials->setCurrentCell(r, ColMovement);
            QMessageBox::warning(this, windowTitle(),
                                 tr("Row %1 (%2): %3.").arg(r + 1).arg(qs(t.mb)).arg(problem));
            return false;
        }
        t.subject = subject;
        t.movement = movement;
        t.isStatic = isStatic;
        t.repetition = isStatic ? 1 : rep;
        t.excluded = m_trials->item(r, ColExcluded)->checkState() == Qt::Checked;
        m_trials->item(r, ColMovement)->setText(qs(movement));
    }
    // One static and unique trial keys per subject.
    std::map<std::string, int> statics;
    std::map<std::string, int> keys;
    for (const io::FoundTrial& t : m_result.trials) {
        if (t.excluded) {
            continue;
        }
        const std::string key = t.subject + "/" + t.movement + "/" + std::to_string(t.repetition);
        if (++(t.isStatic ? statics[t.subject] : keys[key]) > 1) {
            QMessageBox::warning(this, windowTitle(),
                                 t.isStatic ? tr("Subject %1 has more than one static trial: "
                                                 "exclude or untick the others.")
                                                  .arg(qs(t.subject))
                                            : tr("Two trials are %1: change a repetition or "
                                                 "exclude one.")
                                                  .arg(qs(key)));
            return false;
        }
    }
    return true;
}

void NewSessionWizard::assignSelected() {
    QListWidgetItem* item = m_unplaced->currentItem();
    if (item == nullptr || !item->data(Qt::UserRole).isValid()) {
        QMessageBox::information(this, windowTitle(), tr("Select a file that was not placed."));
        return;
    }
    // The table's edits first, so that rebuilding it keeps them.
    for (int r = 0; r < m_trials->rowCount(); ++r) {
        io::FoundTrial& t = m_result.trials[static_cast<size_t>(r)];
        t.subject = m_trials->item(r, ColSubject)->text().trimmed().toStdString();
        t.excluded = m_trials->item(r, ColExcluded)->checkState() == Qt::Checked;
    }
    std::vector<MovementDef> movements;
    if (auto m = loadMovements(getDefaultMovementsPath()); m) {
        movements = *m;
    }
    const auto index = static_cast<size_t>(item->data(Qt::UserRole).toULongLong());
    const auto st = io::assignInitFile(
        m_result, index, m_assignSubject->text().trimmed().toStdString(),
        m_assignMovement->currentText().toStdString(), m_assignRepetition->value(), movements);
    if (!st) {
        QMessageBox::warning(this, windowTitle(), qs(st.error().str()));
        return;
    }
    m_trials->setRowCount(0);
    fillTrials();
}

void NewSessionWizard::fillMarkers() {
    auto model = loadBodyModel(getDefaultModelsDir(), m_result.model);
    if (!model) {
        m_markerStatus->setText(qs(model.error().str()));
        return;
    }
    m_markers->setRowCount(model->measuredCount);
    QStringList labels{QString()};
    for (const auto& l : m_result.staticLabels) {
        labels << qs(l);
    }
    for (int i = 0; i < model->measuredCount; ++i) {
        const std::string& marker = model->mbLabels[static_cast<size_t>(i)];
        m_markers->setItem(i, 0, makeReadOnly(qs(marker)));
        auto* box = new QComboBox;
        box->addItems(labels);
        box->setItemText(0, tr("(none)"));
        const auto it = m_result.markers.matched.find(marker);
        box->setCurrentIndex(it == m_result.markers.matched.end()
                                 ? 0
                                 : std::max(0, static_cast<int>(labels.indexOf(qs(it->second)))));
        connect(box, &QComboBox::currentIndexChanged, this, [this, i] {
            m_markers->setCurrentCell(i, 1);
            updateMarkerStatus();
            updatePreview();
        });
        m_markers->setCellWidget(i, 1, box);
    }
    m_markers->resizeColumnToContents(0);
    updateMarkerStatus();
    if (m_markers->rowCount() > 0) {
        m_markers->setCurrentCell(0, 0);
    }
    updatePreview();
}

std::map<std::string, std::string> NewSessionWizard::getEditedMarkers() const {
    std::map<std::string, std::string> out;
    for (int r = 0; r < m_markers->rowCount(); ++r) {
        const auto* box = qobject_cast<QComboBox*>(m_markers->cellWidget(r, 1));
        out[m_markers->item(r, 0)->text().toStdString()] =
            box == nullptr || box->currentIndex() <= 0 ? "" : box->currentText().toStdString();
    }
    return out;
}

void NewSessionWizard::updateMarkerStatus() {
    const auto edited = getEditedMarkers();
    QStringList unmatched;
    for (const auto& [m, l] : edited) {
        if (l.empty()) {
            unmatched << qs(m);
        }
    }
    QString text = unmatched.isEmpty() ? tr("Every model marker has a label.")
                                       : tr("Unmatched (%1): %2.")
                                             .arg(unmatched.size())
                                             .arg(unmatched.join(QStringLiteral(", ")));
    if (auto un = io::findInitUnavailableSegments(m_result.model, edited); un && !un->empty()) {
        QStringList segs;
        for (const auto& [s, why] : *un) {
            segs << qs(s + " (" + why + ")");
        }
        text += QStringLiteral(" ") +
                tr("Unavailable segments: %1.").arg(segs.join(QStringLiteral("; ")));
    }
    m_markerStatus->setText(text);
}

void NewSessionWizard::updatePreview() {
    scene::SceneContent c;
    c.showTriads = false;
    scene::Skeleton all;
    all.pointRadius = 0.016;
    scene::Skeleton selected;
    selected.color = {1.0, 0.55, 0.0};
    selected.pointRadius = 0.035;
    std::string chosen;
    if (const int r = m_markers->currentRow(); r >= 0) {
        if (const auto* box = qobject_cast<QComboBox*>(m_markers->cellWidget(r, 1));
            box != nullptr && box->currentIndex() > 0) {
            chosen = box->currentText().toStdString();
        }
    }
    for (size_t i = 0; i < m_result.staticLabels.size() && i < m_result.staticPositions.size();
         ++i) {
        const Vec3& p = m_result.staticPositions[i];
        if (!p.allFinite()) {
            continue;
        }
        (m_result.staticLabels[i] == chosen ? selected : all).points.push_back(p);
    }
    c.skeletons = {all, selected};
    m_preview->setContent(c);
    m_preview->setCameraPreset(scene::CameraPreset::Front);
}

void NewSessionWizard::fillSummary() {
    const auto edited = getEditedMarkers();
    size_t unmatched = 0;
    for (const auto& [m, l] : edited) {
        unmatched += l.empty() ? 1 : 0;
    }
    std::set<std::string> subjects;
    size_t trials = 0, statics = 0, excluded = 0;
    for (const io::FoundTrial& t : m_result.trials) {
        if (!t.excluded) {
            subjects.insert(t.subject);
            (t.isStatic ? statics : trials) += 1;
        } else if (!t.isStatic) {
            ++excluded;
        }
    }
    const QString excludedNote =
        excluded == 0 ? QString()
                      : tr("<p>%1 trial(s) excluded: kept in the session, excluded in "
                           "kinframe.json (Edit ▸ Exclude / include brings them back).</p>")
                            .arg(excluded);
    QString unavailable;
    if (auto un = io::findInitUnavailableSegments(m_result.model, edited); un && !un->empty()) {
        QStringList segs;
        for (const auto& [seg, why] : *un) {
            segs << qs(seg + " (" + why + ")");
        }
        unavailable = tr("<p>Unavailable segments (n/a in the statistics, left out of the "
                         "ranking): %1.</p>")
                          .arg(segs.join(QStringLiteral("; ")));
    }
    const QString manifest = qs(m_result.folder) + QStringLiteral("/session.json");
    m_summary->setText(tr("<p>Create <b>%1</b> with %2 subject(s), %3 trial(s) and %4 static "
                          "trial(s), model <b>%5</b>; %6 model marker(s) without a label, %7 "
                          "file(s) not placed.</p><p>Nothing has been written yet. Create "
                          "writes session.json (atomically) and opens the session.</p>")
                           .arg(manifest)
                           .arg(subjects.size())
                           .arg(trials)
                           .arg(statics)
                           .arg(qs(m_result.model))
                           .arg(unmatched)
                           .arg(m_result.countUnplaced()) +
                       unavailable + excludedNote);
    m_replace->setVisible(std::filesystem::exists(m_result.folder + "/session.json"));
}

bool NewSessionWizard::create() {
    const std::string manifest = m_result.folder + "/session.json";
    if (std::filesystem::exists(manifest) && !m_replace->isChecked()) {
        QMessageBox::warning(this, windowTitle(),
                             tr("%1 exists: tick \"Replace\" to write over it.").arg(qs(manifest)));
        return false;
    }
    // Excluded movement trials stay in the session, excluded in kinframe.json (Edit ▸ Exclude /
    // include brings them back); an excluded static trial is left out.
    io::InitResult kept = m_result;
    std::vector<std::string> excluded;
    for (io::FoundTrial& t : kept.trials) {
        if (t.excluded && !t.isStatic) {
            io::TrialRef ref;
            ref.movement = t.movement;
            ref.repetition = t.repetition;
            excluded.push_back(io::Session::makeTrialKey(t.subject, ref));
            t.excluded = false;
        }
    }
    const io::Session s = io::makeInitSession(kept, m_result.folder,
                                              io::makeInitMarkerMap(m_result, getEditedMarkers()));
    if (s.subjects.empty()) {
        QMessageBox::warning(this, windowTitle(), tr("No trial is left to write."));
        return false;
    }
    auto edits = io::loadEdits(s.getEditsPath());
    if (!edits || !edits->readOnlyReason.empty()) {
        QMessageBox::warning(this, windowTitle(),
                             edits ? qs(s.getEditsPath() + ": " + edits->readOnlyReason)
                                   : qs(edits.error().str()));
        return false;
    }
    for (const auto& key : excluded) {
        if (std::find(edits->excludedTrials.begin(), edits->excludedTrials.end(), key) ==
            edits->excludedTrials.end()) {
            edits->excludedTrials.push_back(key);
        }
    }
    if (auto st = io::saveSession(s); !st) {
        QMessageBox::warning(this, windowTitle(), qs(st.error().str()));
        return false;
    }
    if (!excluded.empty()) {
        if (auto st = io::saveEdits(*edits, s.getEditsPath()); !st) {
            QMessageBox::warning(this, windowTitle(), qs(st.error().str()));
            return false;
        }
    }
    m_written = qs(manifest);
    return true;
}

} // namespace kinframe::app
