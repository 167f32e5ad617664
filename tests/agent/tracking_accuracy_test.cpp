// The whole agent's tracking against truth (issue 15): runtime::Agent runs in-process exactly as
// `vireo-agent --no-link --source sim --speed max --select ... --estimates DIR` does, and a
// watcher wrapped around its simulator source notes, at every tracking-camera frame, where the
// target truly is in that frame (its projection through the camera's true pose). tracking.csv's
// tracked centre is then compared with that projection, row by row (matched by stamp).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "closed_loop/harness.h"
#include "runtime/agent.h"
#include "sim/source.h"
#include "text/csv.h"

namespace vireo::testing {
namespace {

namespace fs = std::filesystem;

struct Truth {
  cv::Point2d target_px;  ///< the target's true projection
  cv::Point2d centre_px;  ///< the image centre
};

// Passes every event on unchanged; at each cam_track frame, records the target's true projection.
// The simulator is still at that frame when next() returns it, so its truth is the frame's.
class TruthWatcher : public sensor::FrameSource {
 public:
  TruthWatcher(std::unique_ptr<sensor::FrameSource> inner,
               std::shared_ptr<std::map<std::int64_t, Truth>> truth)
      : inner_(std::move(inner)), truth_(std::move(truth)) {
    sim_ = dynamic_cast<sim::SimulatorSource*>(inner_.get());
  }
  const std::vector<sensor::CameraInfo>& cameras() const override { return inner_->cameras(); }
  std::optional<sensor::Event> next() override {
    auto e = inner_->next();
    const auto* f = e ? std::get_if<sensor::Frame>(&*e) : nullptr;
    if (sim_ && f && f->camera == "cam_track") {
      const sim::Simulator& s = sim_->simulator();
      int index = 0;
      while (s.cameras()[static_cast<std::size_t>(index)].name != "cam_track") ++index;
      const camera::PinholeCamera& cam = s.cameras()[static_cast<std::size_t>(index)].pinhole;
      const auto p = closed_loop::true_projection(s.targets_at(f->stamp_ns).front(), cam,
                                                  s.world_T_camera(index, f->stamp_ns));
      if (p) (*truth_)[f->stamp_ns] = {p->centre_px, {cam.width / 2.0, cam.height / 2.0}};
    }
    return e;
  }
  std::string error() const override { return inner_->error(); }
  sensor::Actuators* actuators() override { return inner_->actuators(); }
  std::optional<std::pair<std::int64_t, std::int64_t>> span_ns() const override {
    return inner_->span_ns();
  }
  std::string description() const override { return inner_->description(); }
  bool watching() const { return sim_ != nullptr; }

 private:
  std::unique_ptr<sensor::FrameSource> inner_;
  sim::SimulatorSource* sim_ = nullptr;
  std::shared_ptr<std::map<std::int64_t, Truth>> truth_;
};

struct Row {
  std::int64_t stamp_ns = 0;
  bool valid = false;
  double u_px = 0, v_px = 0;
};

// tracking.csv's rows (design.md §3.1), read by name with the project's CSV reader.
std::vector<Row> read_tracking_csv(const fs::path& path) {
  std::ifstream in(path);
  auto table = text::read_csv(in, path.filename().string());
  EXPECT_TRUE(table.ok()) << table.error();
  std::vector<Row> rows;
  if (!table.ok()) return rows;
  const text::CsvColumns& c = table->columns;
  const auto stamp = c.require("timestamp_ns"), valid = c.require("valid"), u = c.require("u_px"),
             v = c.require("v_px");
  for (const auto* col : {&stamp, &valid, &u, &v}) EXPECT_TRUE(col->ok()) << col->error();
  if (!stamp.ok() || !valid.ok() || !u.ok() || !v.ok()) return rows;
  for (const text::CsvRow& r : table->rows) {
    Row row;
    const auto t = c.integer(r, *stamp, 0);
    EXPECT_TRUE(t.ok()) << t.error();
    row.stamp_ns = t.ok() ? *t : -1;
    row.valid = r.fields.at(*valid) == "1";
    if (row.valid) {
      const auto x = c.number(r, *u), y = c.number(r, *v);
      EXPECT_TRUE(x.ok() && y.ok()) << "line " << r.line;
      row.u_px = x.ok() ? *x : 0;
      row.v_px = y.ok() ? *y : 0;
    }
    rows.push_back(row);
  }
  return rows;
}

// The static mark of `manual`, selected at 0.5 s, through 8 s of hand-flown roll and pitch
// doublets with heading control on (the figures of the run: see the assertions' messages).
TEST(AgentTrackingAccuracy, TheTrackedCentreIsOnTheTargetsTrueProjection) {
  const fs::path dir = fs::temp_directory_path() / ("vireo-accuracy-" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string estimates = (dir / "est").string();
  const char* argv[] = {"vireo-agent",      "--no-link",
                        "--source",         "sim",
                        "--scenario",       "manual",
                        "--speed",          "max",
                        "--duration",       "8",
                        "--estimates",      estimates.c_str(),
                        "--select",         "cam_track:301,220,36,36@0.5",
                        "--heading-control"};
  auto parsed = runtime::parse_agent_options(static_cast<int>(std::size(argv)), argv, "test");
  ASSERT_TRUE(parsed.options.has_value()) << parsed.text;
  auto truth = std::make_shared<std::map<std::int64_t, Truth>>();
  bool watched = false;
  runtime::Agent agent(*parsed.options, std::nullopt, [&](std::unique_ptr<sensor::FrameSource> s) {
    auto w = std::make_unique<TruthWatcher>(std::move(s), truth);
    watched = w->watching();
    return std::unique_ptr<sensor::FrameSource>(std::move(w));
  });
  ASSERT_EQ(agent.run(), 0);
  ASSERT_TRUE(watched);

  const std::vector<Row> rows = read_tracking_csv(fs::path(estimates) / "tracking.csv");
  ASSERT_GE(rows.size(), 230u);  // 30 Hz for 8 s
  int tracked = 0, after_lock = 0, matched = 0;
  double sq_centre_px2 = 0, max_centre_px = 0;
  std::vector<double> du, dv;  // tracked centre minus true projection
  for (const Row& r : rows) {
    if (r.stamp_ns < 600'000'000) continue;  // the lock frame and after
    ++after_lock;
    const auto t = truth->find(r.stamp_ns);
    if (t == truth->end()) continue;
    ++matched;
    // How far the target truly is from the image centre: the loop's job.
    const cv::Point2d target = t->second.target_px, centre = t->second.centre_px;
    const double cu = target.x - centre.x, cv = target.y - centre.y;
    sq_centre_px2 += cu * cu + cv * cv;
    max_centre_px = std::max(max_centre_px, std::hypot(cu, cv));
    if (!r.valid) continue;
    ++tracked;
    du.push_back(r.u_px - target.x);
    dv.push_back(r.v_px - target.y);
  }
  ASSERT_GT(after_lock, 200);
  EXPECT_EQ(matched, after_lock) << "a tracking row without its frame's truth";
  EXPECT_EQ(tracked, after_lock) << "the mark was lost";
  const closed_loop::AxisStats su = closed_loop::axis_stats(du), sv = closed_loop::axis_stats(dv);
  const double centre_rms_px = std::sqrt(sq_centre_px2 / std::max(matched, 1));
  std::printf(
      "tracked %d of %d frames after lock; tracked centre - true projection: u mean %.2f "
      "std %.2f max %.2f, v mean %.2f std %.2f max %.2f px; true projection - image "
      "centre: RMS %.1f px, max %.1f px\n",
      tracked, after_lock, su.mean, su.std, su.max_abs, sv.mean, sv.std, sv.max_abs, centre_rms_px,
      max_centre_px);
  // The tracker holds the point the operator's box was centred on: a steady offset from the
  // mark's centre (the box is not drawn exactly on it) with little scatter around it.
  EXPECT_LE(std::hypot(su.mean, sv.mean), 6) << "offset of the tracked point from the mark";
  EXPECT_LE(su.std, 1.5) << "tracked point wanders along u";
  EXPECT_LE(sv.std, 1.5) << "tracked point wanders along v";
  EXPECT_LE(std::max(su.max_abs, sv.max_abs), 8);
  // And the loop keeps the mark near the image centre through the doublets.
  EXPECT_LE(centre_rms_px, 20) << "true projection vs image centre, RMS";
  EXPECT_LE(max_centre_px, 60) << "true projection vs image centre, max";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vireo::testing
