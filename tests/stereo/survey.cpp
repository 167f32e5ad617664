#include "stereo/survey.h"

#include <cmath>
#include <optional>
#include <sstream>

#include "geometry/frames.h"
#include "io/sources.h"
#include "sim/simulator.h"
#include "sim/source.h"

namespace vireo::stereo::test {

sim::Scenario stereo_only(sim::Scenario s) {
  for (auto& c : s.cameras) c.enabled = c.name == "cam_left" || c.name == "cam_right";
  return s;
}

SurveyResult run_survey(const sim::Scenario& scenario, double duration_s, std::uint64_t seed,
                        const OdometryConfig& config, const std::function<bool(int)>& blank) {
  SurveyResult res;
  sim::SimulatorOptions o;
  o.duration_s = duration_s;
  o.seed = seed;
  sim::Simulator sim(stereo_only(scenario), o);
  int li = -1, ri = -1;
  for (std::size_t i = 0; i < sim.cameras().size(); ++i) {
    if (sim.cameras()[i].name == "cam_left") li = static_cast<int>(i);
    if (sim.cameras()[i].name == "cam_right") ri = static_cast<int>(i);
  }
  const auto info_l = sim::camera_info(sim.cameras()[li], scenario.pantilt, {});
  const auto info_r = sim::camera_info(sim.cameras()[ri], scenario.pantilt, {});
  auto rig = make_rig(info_l, info_r);
  if (!rig.ok()) return res;
  const geometry::Pose body_T_left = info_l.body_T_sensor;
  StereoOdometry odo(*rig, config);

  std::optional<sim::CameraFrame> left;
  std::optional<geometry::Pose> world_T_body0;
  double yaw0 = 0, true_yaw = 0;
  geometry::Vec3 last_p = geometry::Vec3::Zero();
  double ss_h = 0, ss_bh = 0, ss_yaw = 0, sum_h = 0;
  while (auto ev = sim.next()) {
    auto* f = std::get_if<sim::CameraFrame>(&*ev);
    if (!f) continue;
    if (f->camera_index == li) {
      left = *f;
      continue;
    }
    if (f->camera_index != ri || !left || left->stamp_ns != f->stamp_ns) continue;
    const bool dropout = blank && blank(res.frames);
    const OdometryEstimate e =
        dropout ? odo.update(cv::Mat::zeros(left->image.size(), left->image.type()),
                             cv::Mat::zeros(f->image.size(), f->image.type()), f->stamp_ns)
                : odo.update(left->image, f->image, f->stamp_ns);
    const geometry::Pose world_T_body = left->world_T_camera * body_T_left.inverse();
    const geometry::Vec3 p = world_T_body.translation();
    const double yaw = geometry::euler_from_rotation(world_T_body.linear()).yaw_rad;
    SurveyRow row;
    row.stamp_ns = e.stamp_ns;
    row.valid = e.valid;
    row.reason = e.reason;
    row.height_m = e.height_m;
    row.body_height_m = e.body_height_m;
    row.true_height_m = -left->world_T_camera.translation().z();
    row.true_body_height_m = -p.z();
    row.x_m = e.x_m;
    row.y_m = e.y_m;
    row.yaw_rad = e.yaw_rad;
    row.matched = e.height.matched;
    row.inliers = e.height.inliers;
    row.residual_px = e.height.residual_px;
    row.motion_inliers = e.motion_inliers;
    row.motion_matches = e.motion_matches;
    row.noise_sigma = e.height.noise_sigma;
    row.smoothed = e.height.smoothing_kernel;
    row.patch_sigma = e.height.patch_sigma;
    row.keyframe = e.keyframe;
    if (!world_T_body0 && e.valid) {
      world_T_body0 = world_T_body;
      yaw0 = true_yaw = yaw;
      last_p = p;
    }
    if (world_T_body0) {
      const geometry::Vec3 d = world_T_body0->translation();
      const geometry::Mat3 Rz = Eigen::AngleAxisd(yaw0, geometry::Vec3::UnitZ()).toRotationMatrix();
      const geometry::Vec3 q = Rz.transpose() * (p - d);
      true_yaw = geometry::unwrap_near(yaw, true_yaw);
      row.true_x_m = q.x();
      row.true_y_m = q.y();
      row.true_yaw_rad = true_yaw - yaw0;
      res.distance_m += (p - last_p).head<2>().norm();
      last_p = p;
    }
    ++res.frames;
    if (e.valid) {
      ++res.valid;
      sum_h += row.true_height_m;
      ss_h += std::pow(row.height_m - row.true_height_m, 2);
      ss_bh += std::pow(row.body_height_m - row.true_body_height_m, 2);
      const double ey = row.yaw_rad - row.true_yaw_rad;
      ss_yaw += ey * ey;
      res.max_yaw_err_rad = std::max(res.max_yaw_err_rad, std::abs(ey));
    }
    res.rows.push_back(row);
    left.reset();
  }
  if (res.valid > 0) {
    res.mean_height_m = sum_h / res.valid;
    res.height_rmse_m = std::sqrt(ss_h / res.valid);
    res.body_height_rmse_m = std::sqrt(ss_bh / res.valid);
    res.yaw_rmse_rad = std::sqrt(ss_yaw / res.valid);
  }
  if (!res.rows.empty()) {
    const auto& r = res.rows.back();
    res.end_drift_m = std::hypot(r.x_m - r.true_x_m, r.y_m - r.true_y_m);
  }
  return res;
}

std::string summary(const SurveyResult& r) {
  std::ostringstream s;
  s.precision(4);
  s << r.frames << " frames, " << r.valid << " valid ("
    << (r.frames ? 100.0 * r.valid / r.frames : 0) << " %); height RMSE " << r.height_rmse_m
    << " m = " << (r.mean_height_m > 0 ? 100 * r.height_rmse_m / r.mean_height_m : 0)
    << " % of mean " << r.mean_height_m << " m (body " << r.body_height_rmse_m << " m); end drift "
    << r.end_drift_m << " m = " << (r.distance_m > 0 ? 100 * r.end_drift_m / r.distance_m : 0)
    << " % of " << r.distance_m << " m; yaw RMSE " << geometry::deg(r.yaw_rmse_rad) << " deg (max "
    << geometry::deg(r.max_yaw_err_rad) << ")";
  return s.str();
}

}  // namespace vireo::stereo::test
