#include "SessionMapsDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <set>

namespace kinframe::app {

namespace {
QString qs(const std::string& s) {
    return QString::fromStdString(s);
}
} // namespace

SessionMapsDialog::SessionMapsDialog(SessionController* c, int trial, QWidget* parent)
    : QDialog(parent), m_c(c) {
    setWindowTitle(tr("Bodies and marker map"));
    auto* layout = new QVBoxLayout(this);
    const pipeline::SessionData* d = c->getData();
    const SessionMaps maps = c->getSessionMaps();
    // The body check's diagnosis for the trial: its swap warnings, parsed.
    QString diagnosis;
    if (d != nullptr && trial >= 0 && static_cast<size_t>(trial) < d->trials.size()) {
        for (const std::string& w : d->trials[static_cast<size_t>(trial)].quality.warnings) {
            if (auto swap = pipeline::parseBodySwapWarning(w)) {
                m_swaps.push_back(*swap);
                diagnosis += qs(w) + QLatin1Char('\n');
            }
        }
    }
    m_diagnosis = new QLabel(diagnosis.isEmpty() ? tr("The body check proposes no swap for the "
                                                      "trial shown.")
                                                 : tr("The body check of the trial shown:\n") +
                                                       diagnosis.trimmed());
    m_diagnosis->setWordWrap(true);
    layout->addWidget(m_diagnosis);
    m_swap = new QPushButton(tr("Apply the proposed swap"));
    m_swap->setEnabled(!m_swaps.empty());
    connect(m_swap, &QPushButton::clicked, this, &SessionMapsDialog::applySwaps);
    layout->addWidget(m_swap, 0, Qt::AlignLeft);

    auto* tables = new QHBoxLayout;
    // Bodies: every segment of the model, its body chosen from those the session names (and
    // the shown trial's file has), or none.
    m_bodies = new QTableWidget(0, 2);
    m_bodies->setHorizontalHeaderLabels({tr("Segment"), tr("6-DoF body")});
    std::set<std::string> names;
    for (const auto& [seg, body] : maps.bodies) {
        names.insert(body);
    }
    if (d != nullptr) {
        for (const auto& t : d->trials) {
            names.insert(t.bodyLabels.begin(), t.bodyLabels.end());
        }
        m_bodies->setRowCount(static_cast<int>(d->model.segments.size()));
        for (size_t s = 0; s < d->model.segments.size(); ++s) {
            const std::string& seg = d->model.segments[s].name;
            const int r = static_cast<int>(s);
            auto* item = new QTableWidgetItem(qs(seg));
            item->setFlags(item->flags() & ~Qt::ItemIsEditable);
            m_bodies->setItem(r, 0, item);
            auto* box = new QComboBox;
            box->addItem(tr("(markers)"), QString());
            for (const std::string& n : names) {
                box->addItem(qs(n), qs(n));
            }
            const auto it = maps.bodies.find(seg);
            box->setCurrentIndex(it == maps.bodies.end() ? 0 : box->findData(qs(it->second)));
            m_bodies->setCellWidget(r, 1, box);
        }
    }
    m_bodies->horizontalHeader()->setStretchLastSection(true);
    m_bodies->verticalHeader()->hide();
    tables->addWidget(m_bodies, 1);
    // The marker map: each model marker and the lab's label for it (its own when unmapped).
    m_markers = new QTableWidget(0, 2);
    m_markers->setHorizontalHeaderLabels({tr("KinFrame marker"), tr("Lab's label")});
    if (d != nullptr) {
        const size_t n = std::min(d->model.mbLabels.size(),
                                  static_cast<size_t>(std::max(0, d->model.measuredCount)));
        m_markers->setRowCount(static_cast<int>(n));
        for (size_t i = 0; i < n; ++i) {
            const std::string& label = d->model.mbLabels[i];
            auto* key = new QTableWidgetItem(qs(label));
            key->setFlags(key->flags() & ~Qt::ItemIsEditable);
            m_markers->setItem(static_cast<int>(i), 0, key);
            const auto it = maps.markers.find(label);
            m_markers->setItem(
                static_cast<int>(i), 1,
                new QTableWidgetItem(qs(it == maps.markers.end() ? label : it->second)));
        }
    }
    m_markers->horizontalHeader()->setStretchLastSection(true);
    m_markers->verticalHeader()->hide();
    tables->addWidget(m_markers, 1);
    layout->addLayout(tables, 1);

    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("Apply and reload"));
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
        apply();
        accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(buttons);
    resize(720, 520);
}

SessionMaps SessionMapsDialog::getMaps() const {
    SessionMaps maps;
    for (int r = 0; r < m_bodies->rowCount(); ++r) {
        const auto* box = qobject_cast<const QComboBox*>(m_bodies->cellWidget(r, 1));
        const QString body = box != nullptr ? box->currentData().toString() : QString();
        if (!body.isEmpty()) {
            maps.bodies[m_bodies->item(r, 0)->text().toStdString()] = body.toStdString();
        }
    }
    for (int r = 0; r < m_markers->rowCount(); ++r) {
        const std::string key = m_markers->item(r, 0)->text().toStdString();
        const std::string value = m_markers->item(r, 1)->text().trimmed().toStdString();
        if (!value.empty() && value != key) {
            maps.markers[key] = value; // the identity is the default, not written
        }
    }
    return maps;
}

void SessionMapsDialog::applySwaps() {
    for (const pipeline::BodySwap& s : m_swaps) {
        for (int r = 0; r < m_bodies->rowCount(); ++r) {
            const std::string seg = m_bodies->item(r, 0)->text().toStdString();
            auto* box = qobject_cast<QComboBox*>(m_bodies->cellWidget(r, 1));
            if (box == nullptr || (seg != s.segmentA && seg != s.segmentB)) {
                continue;
            }
            const QString body = qs(seg == s.segmentA ? s.bodyB : s.bodyA);
            int i = box->findData(body);
            if (i < 0) {
                box->addItem(body, body);
                i = box->count() - 1;
            }
            box->setCurrentIndex(i);
        }
    }
    m_swap->setEnabled(false);
}

void SessionMapsDialog::apply() {
    const SessionMaps maps = getMaps();
    QString text = tr("Edit the bodies and marker map");
    if (!m_swaps.empty() && !m_swap->isEnabled()) {
        text = tr("Swap the bodies of %1 and %2")
                   .arg(qs(m_swaps.front().segmentA), qs(m_swaps.front().segmentB));
    }
    m_c->applySessionMaps(maps, text);
}

} // namespace kinframe::app
