#include "tuning/rules_editor.h"

#include <QEvent>
#include <QFontDatabase>
#include <QLabel>
#include <QPlainTextEdit>
#include <QSignalBlocker>
#include <QTextBlock>
#include <QVBoxLayout>

#include <string>

#include "fuzzy/rule_text.h"

namespace vireo::gstuning {
namespace {

constexpr int kDebounceMs = 300;

}  // namespace

RulesEditor::RulesEditor(QWidget* parent) : QWidget(parent) {
  edit_ = new QPlainTextEdit(this);
  edit_->setObjectName(QStringLiteral("rules_text"));
  edit_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  edit_->setLineWrapMode(QPlainTextEdit::NoWrap);
  edit_->setPlaceholderText(tr("if err_px is NB and derr_px is ZE then move_cnt is NB"));
  edit_->installEventFilter(this);
  errors_label_ = new QLabel(this);
  errors_label_->setObjectName(QStringLiteral("rules_errors"));
  errors_label_->setStyleSheet(QStringLiteral("color: #c00000"));
  errors_label_->setWordWrap(true);
  errors_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errors_label_->hide();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(edit_, 1);
  layout->addWidget(errors_label_);

  // Parsing while a rule is half typed would only flash errors; wait for a pause.
  debounce_.setSingleShot(true);
  debounce_.setInterval(kDebounceMs);
  connect(&debounce_, &QTimer::timeout, this, &RulesEditor::check);
  connect(edit_, &QPlainTextEdit::textChanged, this, [this] {
    dirty_ = true;
    debounce_.start();
  });
}

RulesEditor::~RulesEditor() {
  // ~QWidget hides the text, whose focus out must not check() a RulesEditor whose members are gone.
  edit_->removeEventFilter(this);
  edit_->disconnect(this);
}

void RulesEditor::setRules(const std::vector<fuzzy::Rule>& rules) {
  QString text;
  for (const auto& r : rules) text += QString::fromStdString(fuzzy::format_rule(r)) + "\n";
  {
    const QSignalBlocker block(edit_);
    edit_->setPlainText(text);
  }
  debounce_.stop();
  dirty_ = false;
  rules_ = rules;
  errors_.clear();
  errors_label_->clear();
  errors_label_->hide();
  edit_->setExtraSelections({});
}

bool RulesEditor::eventFilter(QObject* watched, QEvent* event) {
  if (watched == edit_ && event->type() == QEvent::FocusOut && dirty_) {
    debounce_.stop();
    check();
  }
  return QWidget::eventFilter(watched, event);
}

void RulesEditor::check() {
  dirty_ = false;
  std::vector<fuzzy::Rule> parsed;
  QStringList errors;
  QList<QTextEdit::ExtraSelection> marks;
  QTextCharFormat bad;
  bad.setBackground(QColor(255, 220, 220));
  bad.setProperty(QTextFormat::FullWidthSelection, true);
  int line = 0;
  for (QTextBlock block = edit_->document()->begin(); block.isValid(); block = block.next()) {
    ++line;  // numbered as the operator sees them, blank lines included
    if (block.text().trimmed().isEmpty()) continue;
    // Untrimmed, so the parser's columns are the operator's.
    auto rule = fuzzy::parse_rule(block.text().toStdString());
    if (rule.ok()) {
      parsed.push_back(std::move(*rule));
      continue;
    }
    errors << QStringLiteral("line %1: %2")
                  .arg(line)
                  .arg(QString::fromStdString(rule.problems().front().message));
    QTextEdit::ExtraSelection mark;
    mark.cursor = QTextCursor(block);
    mark.format = bad;
    marks << mark;
  }
  errors_ = errors.join('\n');
  errors_label_->setText(errors_);
  errors_label_->setVisible(!errors_.isEmpty());
  edit_->setExtraSelections(marks);
  if (!errors.isEmpty() || parsed == rules_) return;
  rules_ = std::move(parsed);
  emit rulesEdited(rules_);
}

}  // namespace vireo::gstuning
