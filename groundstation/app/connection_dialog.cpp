#include "app/connection_dialog.h"

#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace vireo::gsapp {

ConnectionDialog::ConnectionDialog(const QString& agent, const QString& key_file, QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(tr("Connect to an agent"));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  agent_ = new QLineEdit(agent, this);
  agent_->setPlaceholderText(QStringLiteral("127.0.0.1:47800"));
  agent_->setToolTip(tr("The agent's UDP address, HOST:PORT (its --listen)"));
  agent_->setMinimumWidth(320);
  form->addRow(tr("Agent (HOST:PORT)"), agent_);

  auto* key_row = new QHBoxLayout;
  key_ = new QLineEdit(key_file, this);
  key_->setPlaceholderText(tr("key file made with vireo-agent --gen-key FILE"));
  key_->setMinimumWidth(320);
  auto* browse_button = new QPushButton(tr("Browse..."), this);
  connect(browse_button, &QPushButton::clicked, this, &ConnectionDialog::browse);
  key_row->addWidget(key_, 1);
  key_row->addWidget(browse_button);
  form->addRow(tr("Key file"), key_row);
  layout->addLayout(form);

  error_ = new QLabel(this);
  error_->setWordWrap(true);
  error_->setStyleSheet(QStringLiteral("color: #c62828;"));
  error_->setVisible(false);
  layout->addWidget(error_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Connect"));
  connect(buttons, &QDialogButtonBox::accepted, this, &ConnectionDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &ConnectionDialog::reject);
  layout->addWidget(buttons);
}

void ConnectionDialog::setError(const QString& error) {
  error_->setText(error);
  error_->setVisible(!error.isEmpty());
}

QString ConnectionDialog::agentText() const {
  return agent_->text().trimmed();
}
QString ConnectionDialog::keyFile() const {
  return key_->text().trimmed();
}

void ConnectionDialog::accept() {
  auto target = gslink::resolve_target(agentText(), keyFile());
  if (!target) {
    setError(target.error());
    return;
  }
  target_ = target.value();
  QDialog::accept();
}

void ConnectionDialog::browse() {
  const QString start = keyFile().isEmpty() ? QString() : QFileInfo(keyFile()).absolutePath();
  const QString file = QFileDialog::getOpenFileName(this, tr("Key file"), start);
  if (!file.isEmpty()) key_->setText(file);
}

}  // namespace vireo::gsapp
