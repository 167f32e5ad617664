/// @file
/// The tuner's model of one controller slot (pan, tilt or heading), without widgets: what the
/// agent runs (its version and hash from AgentHealth, its exact file fetched with
/// get_controller), the editor's definition with undo/redo and the shared validator's problems,
/// the operator's safety envelope, the apply in flight (sending, on probation, kept, rolled back,
/// rejected) and the live operating point from TrackingState.
///
/// The editor starts from what flies: when the agent's running version changes and the editor
/// holds no edits of its own, it follows the new file; edits are kept across a rollback so the
/// operator can mend them. Commands leave through the signals (MainWindow wires them to the
/// LinkWorker); outcomes come back through the on*() slots.
///
/// GUI thread only.
#pragma once

#include <QObject>
#include <QString>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fuzzy/definition.h"
#include "fuzzy/problem.h"
#include "link/command_report.h"
#include "protocol/controller_file.h"
#include "protocol/schema.h"

namespace vireo::gstuning {

struct ProbationOptions {
  double window_s = 10;
  double max_error_rms_px = 120;
  double max_error_px = 80;
  bool on_target_lost = true;
  bool on_link_lost = true;
};

/// The operator's bounds on one numeric field of a definition ("outputs[0].layout.sector").
struct Bound {
  double lo = 0, hi = 0;
};

/// Every numeric field of a definition an editor can change, named as the validator names fields:
/// inputs[i].min/max, inputs[i].layout.sector/plateau/zero_plateau, inputs[i].terms[k].params[p],
/// the same for outputs, rules[r].weight.
std::vector<std::pair<std::string, double>> numeric_fields(const fuzzy::Definition& d);
/// Sets one of them; false when `field` names none.
bool set_numeric_field(fuzzy::Definition& d, const std::string& field, double value);

/// The slot's error and change inputs, output and rule strengths in one TrackingState.
struct LiveSample {
  bool valid = false;  ///< the target is tracked or coasting and this slot acts on it
  double x = 0, y = 0, output = 0;
  std::vector<double> rule_strengths;  ///< 0..1, table order
  std::int64_t stamp_ns = 0;
};

class SlotTuner : public QObject {
  Q_OBJECT
 public:
  enum class Apply {
    none,
    sending,
    on_probation,
    applied,
    kept,
    rolled_back,
    rejected,
    timed_out,
    ended
  };
  struct ApplyState {
    Apply state = Apply::none;
    std::uint64_t version = 0;
    double time_left_s = 0;
    double window_s = 0;
    double error_rms_px = 0;
    QString reason;
  };

  explicit SlotTuner(QString slot, QObject* parent = nullptr);

  const QString& slot() const { return slot_; }

  // What runs.
  std::uint64_t runningVersion() const { return running_version_; }
  QString runningSha() const { return running_sha_; }
  /// Versions the slot holds, oldest first (from the last controller file received).
  const std::vector<std::uint64_t>& heldVersions() const { return held_; }
  /// The running definition, once its file has been fetched and matched its hash.
  const std::optional<fuzzy::Definition>& runningDefinition() const { return running_def_; }
  /// "running v3 (sha 3fa2c1d0)", or what is missing.
  QString runningText() const;

  // The editor.
  const fuzzy::Definition& edited() const { return edited_; }
  bool hasEdited() const { return has_edited_; }
  /// The shared validator's problems with the edited definition (empty: it may be applied).
  const fuzzy::Problems& problems() const { return problems_; }
  bool differsFromRunning() const;
  /// Puts `d` in the editor: a new undo step, or (`merge`) a change to the last one (a drag).
  /// Refused, with the reason and nothing changed, when it leaves the safety envelope.
  std::optional<QString> edit(const fuzzy::Definition& d, bool merge = false);
  /// Changes one numeric field by `percent` % (of its variable's range for positions, of its
  /// value for layout shapes and weights).
  std::optional<QString> nudge(const std::string& field, double percent);
  bool canUndo() const { return undo_.size() > 1; }
  bool canRedo() const { return !redo_.empty(); }
  void undo();
  void redo();
  /// The editor back to the running definition.
  void revert();
  /// Loads a definition from a file (JSON, FLL, FIS) into the editor: its name must be this slot.
  std::optional<QString> load(const fuzzy::Definition& d);

  // The safety envelope.
  void setBound(const std::string& field, Bound b);
  void clearBound(const std::string& field);
  const std::map<std::string, Bound>& bounds() const { return bounds_; }
  /// Why `d` leaves the envelope, or nothing.
  std::optional<QString> envelopeProblem(const fuzzy::Definition& d) const;

  // Commands.
  /// The version an apply now would carry: above every version seen.
  std::uint64_t nextVersion() const;
  /// Sends the edited definition as nextVersion() on probation. Refused while invalid or
  /// while another apply is being sent.
  std::optional<QString> apply(const ProbationOptions& options);
  void rollback(std::uint64_t version);
  void fetch(std::uint64_t version = 0);
  const ApplyState& applyState() const { return apply_; }
  QString applyText() const;

  // Live.
  const LiveSample& live() const { return live_; }

 public slots:
  void onHealth(const vireo::protocol::AgentHealth& h);
  void onControllerFile(const vireo::protocol::ControllerFile& f);
  void onProbation(const vireo::protocol::ProbationStatus& p);
  void onCommandReport(const vireo::gslink::CommandReport& r);
  void onTracking(const vireo::protocol::TrackingState& t);

 signals:
  void sendController(const QByteArray& file, const vireo::protocol::SetController& params,
                      const QString& description);
  void sendCommand(vireo::protocol::CommandKind kind, const std::vector<std::uint8_t>& body,
                   const QString& description);
  void runningChanged();
  void editedChanged();
  void applyChanged();
  void liveChanged();
  /// One line for the event log ("pan: v4 rolled back by the agent: ...").
  void eventLine(const QString& line);

 private:
  void setEdited(const fuzzy::Definition& d);
  void setApply(ApplyState s);

  QString slot_;
  std::uint64_t running_version_ = 0;
  QString running_sha_;
  std::vector<std::uint64_t> held_;
  std::optional<fuzzy::Definition> running_def_;
  std::uint64_t running_def_version_ = 0;
  std::uint64_t highest_seen_ = 0;
  std::int64_t fetch_sent_ms_ = -1;  ///< a get_controller in flight since (steady ms)

  fuzzy::Definition edited_;
  bool has_edited_ = false;
  fuzzy::Problems problems_;
  std::vector<fuzzy::Definition> undo_;  ///< back() is the editor's state
  std::vector<fuzzy::Definition> redo_;
  std::map<std::string, Bound> bounds_;

  ApplyState apply_;
  QString apply_description_;
  LiveSample live_;
};

}  // namespace vireo::gstuning
