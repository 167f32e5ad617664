/// @file
/// A controller's explicit IF-THEN rules (Definition::rules, beside the table) as editable text,
/// one rule per line in the rule language of fuzzy/rule_text.h. Lines that do not parse are marked
/// and listed under the text; the rules are handed on only when every line parses. Names are not
/// checked against the variables here: the caller's validation does that. GUI thread only.
#pragma once

#include <QString>
#include <QTimer>
#include <QWidget>

#include <vector>

#include "fuzzy/definition.h"

class QLabel;
class QPlainTextEdit;

namespace vireo::gstuning {

class RulesEditor : public QWidget {
  Q_OBJECT

 public:
  explicit RulesEditor(QWidget* parent = nullptr);
  ~RulesEditor() override;

  /// One fuzzy::format_rule() per line; clears the errors. No signal.
  void setRules(const std::vector<fuzzy::Rule>& rules);
  /// The rules of the last text that parsed whole.
  const std::vector<fuzzy::Rule>& rules() const { return rules_; }

  /// The parser's errors, one "line 2: column 9: ..." per bad line ("" when every line parses),
  /// as of the last check (~300 ms after typing stops, or on focus out).
  QString errors() const { return errors_; }

  QPlainTextEdit* textEdit() const { return edit_; }

 signals:
  /// After an edit (debounced ~300 ms, or on focus out), only when every non-empty line parses
  /// and the rules differ from the last ones set or emitted.
  void rulesEdited(const std::vector<vireo::fuzzy::Rule>& rules);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void check();  ///< parses the text, shows its errors, emits when it all parses

  QPlainTextEdit* edit_;
  QLabel* errors_label_;
  QTimer debounce_;
  bool dirty_ = false;  ///< the operator changed the text since the last check
  std::vector<fuzzy::Rule> rules_;
  QString errors_;
};

}  // namespace vireo::gstuning
