#include "kinframe/widgets/Timeline.h"

#include <QPainter>
#include <QStyle>
#include <QStyleOptionSlider>

namespace kinframe::widgets {

Timeline::Timeline(QWidget* parent) : QSlider(Qt::Horizontal, parent) {
    setMinimumHeight(22);
}

void Timeline::setMarkers(int startFrame, int endFrame) {
    m_start = startFrame;
    m_end = endFrame;
    update();
}

void Timeline::paintEvent(QPaintEvent* e) {
    QSlider::paintEvent(e);
    if (maximum() <= minimum()) {
        return;
    }
    QStyleOptionSlider opt;
    initStyleOption(&opt);
    const QRect groove =
        style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderGroove, this);
    const QRect handle =
        style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderHandle, this);
    const int span = groove.width() - handle.width();
    QPainter p(this);
    auto mark = [&](int frame, const QColor& color) {
        if (frame < minimum() || frame > maximum()) {
            return;
        }
        const int x = groove.left() + handle.width() / 2 +
                      QStyle::sliderPositionFromValue(minimum(), maximum(), frame, span);
        p.setPen(QPen(color, 2));
        p.drawLine(x, rect().top() + 1, x, rect().bottom() - 1);
    };
    mark(m_start, QColor(20, 140, 60));
    mark(m_end, QColor(190, 40, 40));
}

} // namespace kinframe::widgets
