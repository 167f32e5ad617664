#include "tuning/tuner_panel.h"

#include <QTabWidget>
#include <QVBoxLayout>

#include "link/link_worker.h"
#include "tuning/slot_page.h"
#include "tuning/slot_tuner.h"

namespace vireo::gstuning {

TunerPanel::TunerPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  tabs_ = new QTabWidget(this);
  for (std::size_t k = 0; k < kSlots.size(); ++k) {
    tuners_[k] = new SlotTuner(QString::fromLatin1(kSlots[k]), this);
    pages_[k] = new SlotPage(*tuners_[k], tabs_);
    tabs_->addTab(pages_[k], QString::fromLatin1(kSlots[k]));
    connect(tuners_[k], &SlotTuner::eventLine, this, &TunerPanel::eventLine);
  }
  layout->addWidget(tabs_);
}

void TunerPanel::connectTo(gslink::LinkWorker* worker) {
  using gslink::LinkWorker;
  for (SlotTuner* t : tuners_) {
    connect(worker, &LinkWorker::healthReceived, t, &SlotTuner::onHealth);
    connect(worker, &LinkWorker::controllerFileReceived, t, &SlotTuner::onControllerFile);
    connect(worker, &LinkWorker::probationStatusReceived, t, &SlotTuner::onProbation);
    connect(worker, &LinkWorker::commandReport, t, &SlotTuner::onCommandReport);
    connect(worker, &LinkWorker::trackingStateReceived, t, &SlotTuner::onTracking);
    connect(t, &SlotTuner::sendController, worker, &LinkWorker::sendController);
    connect(t, &SlotTuner::sendCommand, worker,
            [worker](protocol::CommandKind kind, const std::vector<std::uint8_t>& body,
                     const QString& description) { worker->sendCommand(kind, body, description); });
  }
}

}  // namespace vireo::gstuning
