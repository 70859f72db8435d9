#pragma once
// File ▸ New session from folder…: a wizard over kinframe::io's init (session_init.h). Pick a
// folder; see and edit the trials found and the files not placed; choose the model; fix the
// marker map beside a 3D preview of the static trial's markers; create. Nothing is written
// until Create, and then session.json atomically.

#include "kinframe/io/session_init.h"

#include <QWizard>

class QButtonGroup;
class QCheckBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QComboBox;
class QSpinBox;
class QPushButton;
class QTableWidget;

namespace kinframe::widgets {
class VtkView;
}

namespace kinframe::app {

class NewSessionWizard : public QWizard {
    Q_OBJECT
  public:
    enum PageId { FolderPage, TrialsPage, ModelPage, MarkersPage, CreatePage };

    explicit NewSessionWizard(QWidget* parent = nullptr, const QString& folder = {});

    /// The folder scanned and what was found there (after the folder page).
    [[nodiscard]] const io::InitResult& getResult() const { return m_result; }
    /// The session.json written by Create ("" before).
    [[nodiscard]] QString getWrittenManifest() const { return m_written; }
    /// The marker map as the editor shows it: model marker → file label ("" for none).
    [[nodiscard]] std::map<std::string, std::string> getEditedMarkers() const;

    // Widgets, for tests that drive the wizard as a user does.
    [[nodiscard]] QLineEdit* getFolderEdit() const { return m_folder; }
    [[nodiscard]] QTableWidget* getTrialsTable() const { return m_trials; }
    [[nodiscard]] QListWidget* getUnplacedList() const { return m_unplaced; }
    [[nodiscard]] QTableWidget* getMarkersTable() const { return m_markers; }
    [[nodiscard]] QCheckBox* getReplaceBox() const { return m_replace; }
    [[nodiscard]] QLineEdit* getAssignSubject() const { return m_assignSubject; }
    [[nodiscard]] QComboBox* getAssignMovement() const { return m_assignMovement; }
    [[nodiscard]] QSpinBox* getAssignRepetition() const { return m_assignRepetition; }
    [[nodiscard]] QPushButton* getAssignButton() const { return m_assignButton; }

  private:
    class Page;
    /// A page of the wizard at id, with its title and subtitle.
    Page* addPage(int id, const QString& title, const QString& subTitle);
    bool scanFolder();
    void fillTrials();
    bool readTrials();
    void assignSelected(); // places the selected file not placed by hand
    void fillMarkers();
    void updateMarkerStatus();
    void updatePreview();
    void fillSummary();
    bool create();

    io::InitResult m_result;
    QString m_scanned; // the folder m_result is of
    QString m_written;
    QLineEdit* m_folder = nullptr;
    QLineEdit* m_pattern = nullptr;
    QTableWidget* m_trials = nullptr;
    QListWidget* m_unplaced = nullptr;
    QLineEdit* m_assignSubject = nullptr;
    QComboBox* m_assignMovement = nullptr;
    QSpinBox* m_assignRepetition = nullptr;
    QPushButton* m_assignButton = nullptr;
    QLabel* m_trialsNote = nullptr;
    QButtonGroup* m_model = nullptr;
    QTableWidget* m_markers = nullptr;
    QLabel* m_markerStatus = nullptr;
    widgets::VtkView* m_preview = nullptr;
    QLabel* m_summary = nullptr;
    QCheckBox* m_replace = nullptr;
};

} // namespace kinframe::app
