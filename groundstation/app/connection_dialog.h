/// @file
/// Link > Connect...: the agent's address and the key file, checked before the dialog closes.
#pragma once

#include <QDialog>
#include <QString>

#include <optional>

#include "link/link_target.h"

class QLabel;
class QLineEdit;

namespace vireo::gsapp {

class ConnectionDialog : public QDialog {
  Q_OBJECT
 public:
  ConnectionDialog(const QString& agent, const QString& key_file, QWidget* parent = nullptr);

  /// Shows `error` under the fields (e.g. why the remembered connection failed).
  void setError(const QString& error);
  /// Valid once accepted.
  const std::optional<gslink::LinkTarget>& target() const { return target_; }
  QString agentText() const;
  QString keyFile() const;

  /// Validates with gslink::resolve_target; closes only when valid, else shows the reason.
  void accept() override;

 private:
  void browse();

  QLineEdit* agent_ = nullptr;
  QLineEdit* key_ = nullptr;
  QLabel* error_ = nullptr;
  std::optional<gslink::LinkTarget> target_;
};

}  // namespace vireo::gsapp
