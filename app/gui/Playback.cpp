#include "Playback.h"

#include <algorithm>

#include "kinframe/widgets/Timeline.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QStyle>
#include <QToolButton>

#include <cmath>

namespace kinframe::app {

PlaybackBar::PlaybackBar(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("timeline"));
    auto* row = new QHBoxLayout(this);
    row->setContentsMargins(6, 4, 6, 4);
    m_play = new QToolButton;
    m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
    m_play->setToolTip(tr("Play / pause (Space); step with the arrow keys"));
    m_play->setEnabled(false);
    m_slider = new widgets::Timeline;
    m_slider->setRange(0, 0);
    m_slider->setEnabled(false);
    m_speed = new QComboBox;
    for (double s : {0.25, 0.5, 1.0, 2.0}) {
        m_speed->addItem(QStringLiteral("%1×").arg(s), s);
    }
    m_speed->setCurrentIndex(2);
    m_label = new QLabel(QStringLiteral("0.00 s · 0 %"));
    m_label->setMinimumWidth(150);
    row->addWidget(m_play);
    row->addWidget(m_slider, 1);
    row->addWidget(m_speed);
    row->addWidget(m_label);
    connect(m_play, &QToolButton::clicked, this, &PlaybackBar::togglePlay);
    connect(m_slider, &QSlider::valueChanged, this, [this](int v) {
        if (m_trial != nullptr) {
            setTime(m_trial->mbFull.timeAt(static_cast<size_t>(v)));
        }
    });
    m_timer.setInterval(20);
    connect(&m_timer, &QTimer::timeout, this, &PlaybackBar::tick);
}

void PlaybackBar::setTrial(const pipeline::PreparedTrial& t, bool keepTime) {
    m_trial = &t;
    {
        const QSignalBlocker block(m_slider);
        m_slider->setRange(0, static_cast<int>(t.mbFull.samples) - 1);
        m_slider->setEnabled(true);
        m_slider->setMarkers(
            static_cast<int>(std::lround((t.mbEvents.startS - t.mbFull.t0) * 100.0)),
            static_cast<int>(std::lround((t.mbEvents.endS - t.mbFull.t0) * 100.0)));
    }
    m_play->setEnabled(true);
    setTime(keepTime ? m_time : t.mbEvents.startS);
}

void PlaybackBar::clear() {
    m_timer.stop();
    m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
    m_trial = nullptr;
    m_slider->setEnabled(false);
    m_play->setEnabled(false);
}

void PlaybackBar::setTime(double t) {
    if (m_trial == nullptr) {
        return;
    }
    // Within the trial's frames (a click on a plot may land beyond them).
    if (m_trial->mbFull.samples > 0) {
        t = std::clamp(t, m_trial->mbFull.timeAt(0),
                       m_trial->mbFull.timeAt(m_trial->mbFull.samples - 1));
    }
    m_time = t;
    {
        const QSignalBlocker block(m_slider);
        m_slider->setValue(static_cast<int>(std::lround((t - m_trial->mbFull.t0) * 100.0)));
    }
    const auto& ev = m_trial->mbEvents;
    const double pct = ev.toPercent(t);
    m_label->setText(tr("%1 s · %2 %").arg(t, 0, 'f', 2).arg(pct, 0, 'f', 0));
    emit timeChanged(t);
}

void PlaybackBar::togglePlay() {
    if (m_timer.isActive()) {
        m_timer.stop();
        m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
    } else if (m_trial != nullptr) {
        m_timer.start();
        m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
    }
}

void PlaybackBar::step(int samples) {
    m_slider->setValue(m_slider->value() + samples);
}

void PlaybackBar::tick() {
    if (m_trial == nullptr) {
        return;
    }
    // The recording's real rate × the speed.
    double t = m_time + 0.02 * m_speed->currentData().toDouble();
    if (t > m_trial->mbFull.endTime()) {
        t = m_trial->mbFull.t0;
    }
    setTime(t);
}

} // namespace kinframe::app
