// The tuner (issue 16) on the real widgets: against the real vireo-agent (fetch what flies, drag
// the output sector, apply, the new version runs; a sign-flipped version is rolled back by the
// agent's probation and the page says why; rollback from the history list), and against a fed
// model (a rejection shows the agent's words; an edit outside the envelope or invalid is refused
// with its reason).
#include <gtest/gtest.h>

#include <QCryptographicHash>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>

#include "agent_process.h"
#include "app/event_log.h"
#include "app/main_window.h"
#include "fuzzy_io/formats.h"
#include "fuzzyview/surface_view.h"
#include "fuzzyview/variable_view.h"
#include "link/metatypes.h"
#include "test_files.h"
#include "tuning/slot_page.h"
#include "tuning/slot_tuner.h"
#include "tuning/tuner_panel.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using gstuning::SlotPage;
using gstuning::SlotTuner;
using Apply = SlotTuner::Apply;

std::string pan_text() {
  QFile f(QStringLiteral(VIREO_CONTROLLERS_DIR "/pan.json"));
  EXPECT_TRUE(f.open(QIODevice::ReadOnly));
  return f.readAll().toStdString();
}

fuzzy::Definition pan() {
  auto d = fuzzy_io::from_json(pan_text());
  EXPECT_TRUE(d.ok());
  return *d;
}

QString sha_hex(const std::string& text, int bytes = 32) {
  return QString::fromLatin1(
      QCryptographicHash::hash(QByteArray::fromStdString(text), QCryptographicHash::Sha256)
          .left(bytes)
          .toHex());
}

void flip_sign(fuzzy::Definition& d) {
  for (auto& row : d.table->cells) {
    for (auto& cell : row) {
      if (cell[0] == 'N')
        cell[0] = 'P';
      else if (cell[0] == 'P')
        cell[0] = 'N';
    }
  }
}

// Drags the output's important-sector edge `dx` pixels right.
void drag_sector(gsfuzzyview::VariableView* view, int dx) {
  const QPoint from = view->sectorHandlePosition().toPoint();
  QTest::mousePress(view, Qt::LeftButton, {}, from);
  for (int k = 1; k <= 4; ++k) QTest::mouseMove(view, from + QPoint(dx * k / 4, 0));
  QTest::mouseRelease(view, Qt::LeftButton, {}, from + QPoint(dx, 0));
}

TEST(TunerAgainstTheRealAgent, FetchDragApplyProbationRollbackAndHistory) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  AgentProcess agent(files.keyFile(), {"--source", "sim", "--scenario", "hover-static-target",
                                       "--select", "cam_track:301,220,36,36@1", "--no-log"});
  ASSERT_NE(agent.port(), 0) << agent.output().toStdString();
  gsapp::MainWindow window;
  window.show();
  ASSERT_TRUE(window.showPanel(QStringLiteral("tuner")));
  ASSERT_EQ(
      window.connectToAgent(QStringLiteral("127.0.0.1:%1").arg(agent.port()), files.keyFile()),
      QString());
  SlotPage* page = window.tunerPanel()->page(0);
  SlotTuner& tuner = page->tuner();

  // What flies, fetched from the agent: the shipped file, byte for byte (its hash matched).
  ASSERT_TRUE(wait_until([&] { return tuner.runningDefinition().has_value(); }, 15000))
      << agent.output().toStdString();
  EXPECT_EQ(*tuner.runningDefinition(), pan());
  EXPECT_EQ(tuner.runningSha(), sha_hex(pan_text()));
  EXPECT_EQ(page->runningLabel()->text(),
            QStringLiteral("pan: running v1 (sha %1)").arg(sha_hex(pan_text(), 4)));
  EXPECT_FALSE(page->applyButton()->isEnabled());  // nothing to apply yet

  // Drag the output's sector wider: the definition and the surface change.
  const double sector_before = tuner.edited().outputs[0].layout->sector;
  drag_sector(page->variableView(2), 40);
  const double sector_after = tuner.edited().outputs[0].layout->sector;
  EXPECT_GT(sector_after, sector_before + 0.05);
  ASSERT_TRUE(page->change().has_value());
  EXPECT_GT(page->change()->max_abs_change, 0.5);
  EXPECT_TRUE(page->applyButton()->isEnabled());
  EXPECT_TRUE(tuner.canUndo());

  // Apply: "running" changes only when the agent has it.
  page->applyEdits(true);
  EXPECT_EQ(tuner.applyState().state, Apply::sending);
  EXPECT_TRUE(page->runningLabel()->text().startsWith(QStringLiteral("pan: running v1")));
  ASSERT_TRUE(wait_until([&] { return tuner.runningVersion() == 2; }, 5000))
      << page->applyLabel()->text().toStdString();
  fuzzy::Definition v2 = tuner.edited();
  v2.version = 2;
  EXPECT_TRUE(
      agent.output().contains(QStringLiteral("controller pan: version 2 installed (sha256 %1)")
                                  .arg(sha_hex(fuzzy_io::to_json(v2), 4))))
      << agent.output().toStdString();
  EXPECT_TRUE(page->runningLabel()->text().startsWith(QStringLiteral("pan: running v2")));
  // Kept after its window, the target tracked all along.
  ASSERT_TRUE(wait_until([&] { return tuner.applyState().state == Apply::kept; }, 15000))
      << page->applyLabel()->text().toStdString() << "\n"
      << agent.output().toStdString();
  EXPECT_TRUE(page->applyLabel()->text().startsWith(QStringLiteral("v2 kept: kept after 10.0 s")))
      << page->applyLabel()->text().toStdString();
  EXPECT_TRUE(tuner.live().valid);

  // A pan controller with its output sign flipped: the agent rolls it back within its window.
  fuzzy::Definition flipped = tuner.edited();
  flip_sign(flipped);
  ASSERT_FALSE(tuner.load(flipped).has_value());
  page->applyEdits(true);
  ASSERT_TRUE(wait_until([&] { return tuner.applyState().state == Apply::rolled_back; }, 12000))
      << page->applyLabel()->text().toStdString() << "\n"
      << agent.output().toStdString();
  EXPECT_TRUE(
      page->applyLabel()->text().startsWith(QStringLiteral("v3 rolled back by the agent: ")))
      << page->applyLabel()->text().toStdString();
  EXPECT_TRUE(window.eventLog()->toPlainText().contains(QStringLiteral("pan: v3 rolled back")));
  ASSERT_TRUE(wait_until([&] { return tuner.runningVersion() == 2; }, 3000));
  // The operator's edit stays in the editor, to be mended.
  EXPECT_EQ(tuner.edited().table, flipped.table);

  // The history list holds every version; one click rolls back to v1.
  ASSERT_TRUE(wait_until([&] { return page->historyList()->count() == 3; }, 3000));
  EXPECT_EQ(page->historyList()->item(0)->text(), QStringLiteral("v1"));
  EXPECT_EQ(page->historyList()->item(1)->text(), QStringLiteral("v2 (running)"));
  EXPECT_EQ(page->historyList()->item(2)->text(), QStringLiteral("v3"));
  page->historyList()->setCurrentRow(0);
  page->rollbackSelected();
  ASSERT_TRUE(wait_until([&] { return tuner.runningVersion() == 1; }, 5000));
  EXPECT_TRUE(wait_until(
      [&] { return page->runningLabel()->text().startsWith(QStringLiteral("pan: running v1")); },
      2000));
}

// A tuner fed as the link would feed it: v1 of the shipped pan controller runs.
struct Fed {
  SlotTuner tuner{QStringLiteral("pan")};
  SlotPage page{tuner};
  Fed() {
    gslink::register_link_metatypes();  // for the signal spies
    protocol::AgentHealth h;
    const QByteArray sha =
        QCryptographicHash::hash(QByteArray::fromStdString(pan_text()), QCryptographicHash::Sha256);
    h.controllers.push_back({"pan", 1, std::vector<std::uint8_t>(sha.begin(), sha.end()), 1});
    tuner.onHealth(h);
    protocol::ControllerFile f;
    f.info.slot = "pan";
    f.info.version = 1;
    f.info.running = 1;
    f.info.sha256.assign(sha.begin(), sha.end());
    f.info.held = {{1}};
    f.text = pan_text();
    tuner.onControllerFile(f);
    page.resize(1200, 700);
    page.show();
  }
};

TEST(TunerPage, ApplySendsTheWholeFileOnProbationAndARejectionShowsTheAgentsWords) {
  Fed fed;
  QSignalSpy sent(&fed.tuner, &SlotTuner::sendController);
  ASSERT_FALSE(fed.tuner.nudge("outputs[0].layout.sector", 10).has_value());
  EXPECT_NEAR(fed.tuner.edited().outputs[0].layout->sector, 0.33, 1e-12);  // 0.3 + 10 %
  fed.page.applyEdits(true);
  ASSERT_EQ(sent.count(), 1);
  const QByteArray file = sent.at(0).at(0).toByteArray();
  const auto params = sent.at(0).at(1).value<protocol::SetController>();
  EXPECT_EQ(sent.at(0).at(2).toString(), QStringLiteral("set_controller pan v2"));
  auto d = fuzzy_io::from_json(file.toStdString());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->version, 2u);  // above every version the slot ran
  EXPECT_NEAR(d->outputs[0].layout->sector, 0.33, 1e-12);
  EXPECT_EQ(params.slot, "pan");
  EXPECT_FLOAT_EQ(params.probation_s, 10);
  EXPECT_FLOAT_EQ(params.max_error_rms_px, 120);
  EXPECT_FLOAT_EQ(params.max_error_px, 80);
  EXPECT_EQ(params.probation_flags, 3);
  EXPECT_EQ(fed.page.applyLabel()->text(), QStringLiteral("v2: sending..."));

  gslink::CommandReport r;
  r.kind = protocol::CommandKind::set_controller;
  r.description = QStringLiteral("set_controller pan v2");
  r.status = gslink::CommandReport::Status::rejected;
  r.reason = QStringLiteral(
      "set_controller: pan: version: version 2 is not above 4, the highest "
      "installed [version_not_newer]");
  fed.tuner.onCommandReport(r);
  EXPECT_EQ(fed.page.applyLabel()->text(), "v2 rejected: " + r.reason);
  EXPECT_TRUE(fed.page.runningLabel()->text().startsWith(QStringLiteral("pan: running v1")));
  EXPECT_TRUE(fed.page.applyButton()->isEnabled());  // mend and apply again
}

TEST(TunerPage, AnEditOutsideTheEnvelopeOrInvalidIsRefusedWithItsReason) {
  Fed fed;
  fed.tuner.setBound("outputs[0].layout.sector", {0.2, 0.35});
  drag_sector(fed.page.variableView(2), 80);  // far beyond 0.35
  EXPECT_DOUBLE_EQ(fed.tuner.edited().outputs[0].layout->sector, 0.3);
  EXPECT_TRUE(
      fed.page.problemsLabel()->text().startsWith(QStringLiteral("outputs[0].layout.sector: ")))
      << fed.page.problemsLabel()->text().toStdString();
  EXPECT_TRUE(fed.page.problemsLabel()->text().contains(
      QStringLiteral("is outside the safety envelope 0.2..0.35")));
  EXPECT_FALSE(fed.tuner.canUndo());

  // An invalid definition is kept in the editor with the validator's words, and cannot be applied.
  fuzzy::Definition bad = fed.tuner.edited();
  bad.inputs[0].min = 400;  // above its max
  ASSERT_FALSE(fed.tuner.edit(bad).has_value());
  ASSERT_FALSE(fed.tuner.problems().empty());
  EXPECT_TRUE(fed.page.problemsLabel()->text().contains(QStringLiteral("inputs[0]")))
      << fed.page.problemsLabel()->text().toStdString();
  EXPECT_FALSE(fed.page.applyButton()->isEnabled());
  auto why = fed.tuner.apply({});
  ASSERT_TRUE(why.has_value());
  EXPECT_TRUE(why->startsWith(QStringLiteral("the definition is not valid: inputs[0]")));
  fed.tuner.undo();
  EXPECT_TRUE(fed.tuner.problems().empty());
}

TEST(TunerPage, TheLiveOperatingPointReachesTheCursorsGridAndTrail) {
  Fed fed;
  protocol::TrackingState t;
  t.state = 1;
  t.err_u_px = 42;
  t.derr_u_px = -7;
  t.pan_move_cnt = 3.5f;
  t.pan_rules.assign(49, 0);
  t.pan_rules[24] = 255;
  t.stamp_ns = 1'000'000'000;
  fed.tuner.onTracking(t);
  EXPECT_TRUE(fed.tuner.live().valid);
  EXPECT_DOUBLE_EQ(fed.page.variableView(0)->cursorValue(), 42);
  EXPECT_DOUBLE_EQ(fed.page.variableView(1)->cursorValue(), -7);
  EXPECT_DOUBLE_EQ(fed.page.variableView(2)->cursorValue(), 3.5);
  EXPECT_EQ(fed.page.surfaceView()->trailSize(), 1u);
  t.state = 0;  // released: no cursor
  fed.tuner.onTracking(t);
  EXPECT_TRUE(std::isnan(fed.page.variableView(0)->cursorValue()));
}

}  // namespace
}  // namespace vireo::gstest
