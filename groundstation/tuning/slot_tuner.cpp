#include "tuning/slot_tuner.h"

#include <QDateTime>
#include <QElapsedTimer>

#include <algorithm>
#include <cmath>

#include "fuzzy/validate.h"
#include "fuzzy_io/formats.h"
#include "protocol/codec.h"

namespace vireo::gstuning {

namespace {

using Fields = std::vector<std::pair<std::string, double>>;

template <class V>
void variable_fields(const std::string& at, const V& v, Fields& out) {
  out.emplace_back(at + ".min", v.min);
  out.emplace_back(at + ".max", v.max);
  if (v.layout) {
    out.emplace_back(at + ".layout.sector", v.layout->sector);
    out.emplace_back(at + ".layout.plateau", v.layout->plateau);
    if (v.layout->zero_plateau)
      out.emplace_back(at + ".layout.zero_plateau", *v.layout->zero_plateau);
  }
  for (std::size_t k = 0; k < v.terms.size(); ++k) {
    for (std::size_t p = 0; p < v.terms[k].params.size(); ++p) {
      out.emplace_back(at + ".terms[" + std::to_string(k) + "].params[" + std::to_string(p) + "]",
                       v.terms[k].params[p]);
    }
  }
}

// The field's value slot in `d`, or null.
template <class V>
double* variable_slot(V& v, const std::string& rest) {
  if (rest == ".min") return &v.min;
  if (rest == ".max") return &v.max;
  if (v.layout && rest == ".layout.sector") return &v.layout->sector;
  if (v.layout && rest == ".layout.plateau") return &v.layout->plateau;
  if (v.layout && v.layout->zero_plateau && rest == ".layout.zero_plateau") {
    return &*v.layout->zero_plateau;
  }
  std::size_t k = 0, p = 0;
  if (std::sscanf(rest.c_str(), ".terms[%zu].params[%zu]", &k, &p) == 2 && k < v.terms.size() &&
      p < v.terms[k].params.size()) {
    return &v.terms[k].params[p];
  }
  return nullptr;
}

double* field_slot(fuzzy::Definition& d, const std::string& field, double* range = nullptr) {
  std::size_t i = 0;
  int used = 0;
  auto rest = [&] { return field.substr(static_cast<std::size_t>(used)); };
  auto within = [&](auto& v) -> double* {
    if (range) *range = v.max - v.min;
    return variable_slot(v, rest());
  };
  if (std::sscanf(field.c_str(), "inputs[%zu]%n", &i, &used) == 1 && used > 0 &&
      i < d.inputs.size()) {
    return within(d.inputs[i]);
  }
  if (std::sscanf(field.c_str(), "outputs[%zu]%n", &i, &used) == 1 && used > 0 &&
      i < d.outputs.size()) {
    return within(d.outputs[i]);
  }
  if (std::sscanf(field.c_str(), "rules[%zu].weight%n", &i, &used) == 1 && used > 0 &&
      i < d.rules.size()) {
    return &d.rules[i].weight;
  }
  return nullptr;
}

QString number(double v) {
  return QString::number(v, 'g', 6);
}

std::int64_t steady_ms() {
  static QElapsedTimer clock = [] {
    QElapsedTimer t;
    t.start();
    return t;
  }();
  return clock.elapsed();
}

bool same_but_version(fuzzy::Definition a, const fuzzy::Definition& b) {
  a.version = b.version;
  return a == b;
}

}  // namespace

std::vector<std::pair<std::string, double>> numeric_fields(const fuzzy::Definition& d) {
  Fields out;
  for (std::size_t i = 0; i < d.inputs.size(); ++i) {
    variable_fields("inputs[" + std::to_string(i) + "]", d.inputs[i], out);
  }
  for (std::size_t j = 0; j < d.outputs.size(); ++j) {
    variable_fields("outputs[" + std::to_string(j) + "]", d.outputs[j], out);
  }
  for (std::size_t r = 0; r < d.rules.size(); ++r) {
    out.emplace_back("rules[" + std::to_string(r) + "].weight", d.rules[r].weight);
  }
  return out;
}

bool set_numeric_field(fuzzy::Definition& d, const std::string& field, double value) {
  double* slot = field_slot(d, field);
  if (!slot) return false;
  *slot = value;
  return true;
}

SlotTuner::SlotTuner(QString slot, QObject* parent) : QObject(parent), slot_(std::move(slot)) {
  edited_.name = slot_.toStdString();
  undo_.push_back(edited_);
}

QString SlotTuner::runningText() const {
  if (running_version_ == 0) return tr("no agent heard");
  QString text = tr("running v%1 (sha %2)").arg(running_version_).arg(running_sha_.left(8));
  if (!running_def_) text += tr(", fetching its file...");
  return text;
}

bool SlotTuner::differsFromRunning() const {
  return !running_def_ || !same_but_version(edited_, *running_def_);
}

std::optional<QString> SlotTuner::envelopeProblem(const fuzzy::Definition& d) const {
  for (const auto& [field, value] : numeric_fields(d)) {
    auto b = bounds_.find(field);
    if (b == bounds_.end()) continue;
    if (value < b->second.lo || value > b->second.hi) {
      return QStringLiteral("%1: %2 is outside the safety envelope %3..%4")
          .arg(QString::fromStdString(field), number(value), number(b->second.lo),
               number(b->second.hi));
    }
  }
  return std::nullopt;
}

std::optional<QString> SlotTuner::edit(const fuzzy::Definition& d, bool merge) {
  if (auto why = envelopeProblem(d)) return why;
  if (merge && undo_.size() > 1)
    undo_.back() = d;
  else
    undo_.push_back(d);
  redo_.clear();
  setEdited(d);
  return std::nullopt;
}

std::optional<QString> SlotTuner::nudge(const std::string& field, double percent) {
  fuzzy::Definition d = edited_;
  double range = 0;
  double* slot = field_slot(d, field, &range);
  if (!slot) return QStringLiteral("%1: no such field").arg(QString::fromStdString(field));
  const bool relative =
      field.find(".layout.") != std::string::npos || field.find(".weight") != std::string::npos;
  *slot += percent / 100.0 * (relative ? std::abs(*slot) : range);
  return edit(d);
}

void SlotTuner::undo() {
  if (!canUndo()) return;
  redo_.push_back(undo_.back());
  undo_.pop_back();
  setEdited(undo_.back());
}

void SlotTuner::redo() {
  if (!canRedo()) return;
  undo_.push_back(redo_.back());
  redo_.pop_back();
  setEdited(undo_.back());
}

void SlotTuner::revert() {
  if (running_def_) edit(*running_def_);
}

std::optional<QString> SlotTuner::load(const fuzzy::Definition& d) {
  if (d.name != slot_.toStdString()) {
    return QStringLiteral("the file's controller is '%1', not '%2'")
        .arg(QString::fromStdString(d.name), slot_);
  }
  return edit(d);
}

void SlotTuner::setBound(const std::string& field, Bound b) {
  bounds_[field] = b;
}

void SlotTuner::clearBound(const std::string& field) {
  bounds_.erase(field);
}

void SlotTuner::setEdited(const fuzzy::Definition& d) {
  edited_ = d;
  has_edited_ = true;
  problems_ = fuzzy::validate(edited_);
  emit editedChanged();
}

std::uint64_t SlotTuner::nextVersion() const {
  std::uint64_t top = std::max(highest_seen_, running_version_);
  for (std::uint64_t v : held_) top = std::max(top, v);
  return std::max(top, apply_.version) + 1;
}

std::optional<QString> SlotTuner::apply(const ProbationOptions& options) {
  if (running_version_ == 0) return tr("no agent heard yet");
  if (!problems_.empty()) {
    return tr("the definition is not valid: %1")
        .arg(QString::fromStdString(fuzzy::to_string(problems_.front())));
  }
  if (apply_.state == Apply::sending) return tr("v%1 is still being sent").arg(apply_.version);
  fuzzy::Definition d = edited_;
  d.version = nextVersion();
  const std::string text = fuzzy_io::to_json(d);
  protocol::SetController params;
  params.slot = slot_.toStdString();
  params.probation_s = static_cast<float>(options.window_s);
  params.max_error_rms_px = static_cast<float>(options.max_error_rms_px);
  params.max_error_px = static_cast<float>(options.max_error_px);
  params.probation_flags =
      (options.on_target_lost ? protocol::SetController::kRollbackOnTargetLost : 0) |
      (options.on_link_lost ? protocol::SetController::kRollbackOnLinkLost : 0);
  ApplyState s;
  s.state = Apply::sending;
  s.version = d.version;
  s.window_s = options.window_s;
  apply_description_ = QStringLiteral("set_controller %1 v%2").arg(slot_).arg(d.version);
  setApply(s);
  emit sendController(QByteArray::fromStdString(text), params, apply_description_);
  return std::nullopt;
}

void SlotTuner::rollback(std::uint64_t version) {
  emit sendCommand(
      protocol::CommandKind::rollback_controller,
      protocol::encode_struct(protocol::RollbackController{slot_.toStdString(), version}),
      QStringLiteral("rollback_controller %1 v%2").arg(slot_).arg(version));
}

void SlotTuner::fetch(std::uint64_t version) {
  fetch_sent_ms_ = steady_ms();
  emit sendCommand(protocol::CommandKind::get_controller,
                   protocol::encode_struct(protocol::GetController{slot_.toStdString(), version}),
                   QStringLiteral("get_controller %1 v%2").arg(slot_).arg(version));
}

void SlotTuner::onHealth(const protocol::AgentHealth& h) {
  for (const protocol::ControllerStatus& c : h.controllers) {
    if (QString::fromStdString(c.slot) != slot_) continue;
    QString sha;
    for (std::uint8_t b : c.sha256) sha += QStringLiteral("%1").arg(b, 2, 16, QLatin1Char('0'));
    highest_seen_ = std::max(highest_seen_, c.version);
    const bool changed = c.version != running_version_ || sha != running_sha_;
    running_version_ = c.version;
    running_sha_ = sha;
    if (changed) emit runningChanged();
    const bool have_file = running_def_ && running_def_version_ == c.version;
    const bool fetching = fetch_sent_ms_ >= 0 && steady_ms() - fetch_sent_ms_ < 2000;
    if ((!have_file || changed) && !fetching) fetch(0);
  }
}

void SlotTuner::onControllerFile(const protocol::ControllerFile& f) {
  if (QString::fromStdString(f.info.slot) != slot_) return;
  fetch_sent_ms_ = -1;
  held_.clear();
  for (const protocol::HeldVersion& v : f.info.held) held_.push_back(v.version);
  auto parsed = fuzzy_io::from_json(f.text);
  if (!parsed) {
    emit eventLine(tr("%1: the agent's file of v%2 does not parse here: %3")
                       .arg(slot_)
                       .arg(f.info.version)
                       .arg(QString::fromStdString(fuzzy::to_string(parsed.error().front()))));
    return;
  }
  if (!f.info.running) {
    // Asked for from the history: into the editor, to look at or apply again.
    if (auto why = edit(*parsed)) emit eventLine(slot_ + ": " + *why);
    emit runningChanged();
    return;
  }
  // The editor follows what runs unless it holds edits of its own, or holds the version the
  // agent just rolled back (the operator will want to mend that one, not lose it).
  const bool holds_rolled_back = apply_.state == Apply::rolled_back && running_def_ &&
                                 running_def_version_ == apply_.version &&
                                 same_but_version(edited_, *running_def_);
  const bool follow = !holds_rolled_back &&
                      (!running_def_ || !has_edited_ || same_but_version(edited_, *running_def_) ||
                       apply_.version == f.info.version);
  running_def_ = *parsed;
  running_def_version_ = f.info.version;
  if (follow) {
    undo_ = {*parsed};
    redo_.clear();
    setEdited(*parsed);
  }
  emit runningChanged();
}

void SlotTuner::onProbation(const protocol::ProbationStatus& p) {
  if (QString::fromStdString(p.slot) != slot_ || p.version != apply_.version) return;
  ApplyState s = apply_;
  s.time_left_s = p.time_left_s;
  s.window_s = p.window_s;
  s.error_rms_px = p.error_rms_px;
  s.reason = QString::fromStdString(p.reason);
  const Apply before = apply_.state;
  s.state = p.state == 1   ? Apply::on_probation
            : p.state == 2 ? Apply::kept
            : p.state == 3 ? Apply::rolled_back
                           : Apply::ended;
  setApply(s);
  if (s.state != before && s.state != Apply::on_probation) {
    emit eventLine(slot_ + ": " + applyText());
  }
}

void SlotTuner::onCommandReport(const gslink::CommandReport& r) {
  if (r.kind != protocol::CommandKind::set_controller || r.description != apply_description_) {
    return;
  }
  using Status = gslink::CommandReport::Status;
  ApplyState s = apply_;
  switch (r.status) {
    case Status::sent:
      return;
    case Status::applied:
      // Probation statuses may have come first; they decide from here.
      if (s.state == Apply::sending) {
        s.state = s.window_s > 0 ? Apply::on_probation : Apply::applied;
        s.time_left_s = s.window_s;
      }
      break;
    case Status::rejected:
      s.state = Apply::rejected;
      s.reason = r.reason;
      break;
    case Status::not_sent:
    case Status::timed_out:
      s.state = Apply::timed_out;
      s.reason = r.reason;
      break;
  }
  setApply(s);
  if (s.state == Apply::rejected || s.state == Apply::timed_out) {
    emit eventLine(slot_ + ": " + applyText());
  }
  fetch(0);  // the held versions changed (or not): the history list follows
}

void SlotTuner::onTracking(const protocol::TrackingState& t) {
  LiveSample s;
  s.stamp_ns = t.stamp_ns;
  const bool target = t.state == 1 || t.state == 2;
  const std::vector<std::uint8_t>* rules = nullptr;
  if (slot_ == QLatin1String("pan")) {
    s = {target, t.err_u_px, t.derr_u_px, t.pan_move_cnt, {}, t.stamp_ns};
    rules = &t.pan_rules;
  } else if (slot_ == QLatin1String("tilt")) {
    s = {target, t.err_v_px, t.derr_v_px, t.tilt_move_cnt, {}, t.stamp_ns};
    rules = &t.tilt_rules;
  } else {
    s = {target && t.heading_engaged,
         t.bearing_u_px,
         t.derr_u_px,
         t.heading_change_rad,
         {},
         t.stamp_ns};
    rules = &t.heading_rules;
  }
  s.rule_strengths.reserve(rules->size());
  for (std::uint8_t r : *rules) s.rule_strengths.push_back(r / 255.0);
  live_ = std::move(s);
  emit liveChanged();
}

void SlotTuner::setApply(ApplyState s) {
  apply_ = std::move(s);
  emit applyChanged();
}

QString SlotTuner::applyText() const {
  const ApplyState& a = apply_;
  const QString v = QStringLiteral("v%1").arg(a.version);
  switch (a.state) {
    case Apply::none:
      return {};
    case Apply::sending:
      return tr("%1: sending...").arg(v);
    case Apply::on_probation:
      return tr("%1 on probation: %2 s left, error RMS %3 px")
          .arg(v)
          .arg(a.time_left_s, 0, 'f', 1)
          .arg(a.error_rms_px, 0, 'f', 1);
    case Apply::applied:
      return tr("%1 applied (no probation)").arg(v);
    case Apply::kept:
      return tr("%1 kept: %2").arg(v, a.reason);
    case Apply::rolled_back:
      return tr("%1 rolled back by the agent: %2").arg(v, a.reason);
    case Apply::rejected:
      return tr("%1 rejected: %2").arg(v, a.reason);
    case Apply::timed_out:
      return tr("%1 not acknowledged: %2").arg(v, a.reason);
    case Apply::ended:
      return tr("%1 probation ended: %2").arg(v, a.reason);
  }
  return {};
}

}  // namespace vireo::gstuning
