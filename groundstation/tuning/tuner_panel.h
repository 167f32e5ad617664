/// @file
/// The "Tuner" dock (issue 16): one tab per controller slot (pan, tilt, heading), each a SlotPage
/// over its SlotTuner. connectTo() wires the tuners to the link: AgentHealth (what runs),
/// controller files (get_controller's answers), probation statuses, command reports and tracking
/// state in; controller files, set_controller, rollback_controller and get_controller out.
/// Only the tab shown draws the live data; the others keep their models up to date.
/// GUI thread only.
#pragma once

#include <QString>
#include <QWidget>

#include <array>

class QTabWidget;

namespace vireo::gslink {
class LinkWorker;
}

namespace vireo::gstuning {

class SlotPage;
class SlotTuner;

class TunerPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::array<const char*, 3> kSlots = {"pan", "tilt", "heading"};

  explicit TunerPanel(QWidget* parent = nullptr);

  void connectTo(gslink::LinkWorker* worker);
  SlotTuner* tuner(int index) const { return tuners_.at(index); }
  SlotPage* page(int index) const { return pages_.at(index); }
  QTabWidget* tabs() const { return tabs_; }

 signals:
  /// The tuners' lines for the event log ("pan: v4 rolled back by the agent: ...").
  void eventLine(const QString& line);

 private:
  QTabWidget* tabs_ = nullptr;
  std::array<SlotTuner*, 3> tuners_{};
  std::array<SlotPage*, 3> pages_{};
};

}  // namespace vireo::gstuning
