#include "link/command_text.h"

namespace vireo::gslink {

QString command_kind_name(protocol::CommandKind kind) {
  const QString name = QString::fromLatin1(protocol::to_string(kind));
  if (name != QLatin1String("unknown")) return name;
  return QStringLiteral("command kind %1").arg(static_cast<int>(kind));
}

QString status_name(CommandReport::Status status) {
  using Status = CommandReport::Status;
  switch (status) {
    case Status::not_sent:
      return QStringLiteral("not sent");
    case Status::sent:
      return QStringLiteral("sent");
    case Status::applied:
      return QStringLiteral("applied");
    case Status::rejected:
      return QStringLiteral("rejected");
    case Status::timed_out:
      return QStringLiteral("timed out");
  }
  return QStringLiteral("unknown");
}

QString describe(const CommandReport& r) {
  using Status = CommandReport::Status;
  QString line = QStringLiteral("command ");
  if (r.command_id) line += QString::number(r.command_id) + " ";
  line += r.description.isEmpty() ? command_kind_name(r.kind) : r.description;
  line += ": " + status_name(r.status);
  if (r.status == Status::applied || r.status == Status::rejected ||
      r.status == Status::timed_out) {
    line += QStringLiteral(" (%1 attempt%2)").arg(r.attempts).arg(r.attempts == 1 ? "" : "s");
  }
  if (!r.reason.isEmpty()) line += ": " + r.reason;
  return line;
}

}  // namespace vireo::gslink
