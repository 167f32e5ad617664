#include "app/event_log.h"

#include <QDateTime>
#include <QFontDatabase>

namespace vireo::gsapp {

EventLog::EventLog(QWidget* parent) : QPlainTextEdit(parent) {
  setReadOnly(true);
  setMaximumBlockCount(kMaxLines);
  setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  setLineWrapMode(QPlainTextEdit::NoWrap);
  setPlaceholderText(tr("Link events, commands and their acks appear here."));
}

void EventLog::addLine(const QString& line) {
  appendPlainText(QDateTime::currentDateTime().toString(QStringLiteral("hh:mm:ss.zzz")) + "  " +
                  line);
}

bool EventLog::contains(const QString& text) const {
  return toPlainText().contains(text);
}

}  // namespace vireo::gsapp
