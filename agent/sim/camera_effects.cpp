#include "sim/camera_effects.h"

#include <algorithm>
#include <cmath>

#include "sim/random.h"

namespace vireo::sim {

void AutoExposure::measured(double mean) {
  if (!p_.enabled) return;
  for (int i = 7; i > 0; --i) history_[i] = history_[i - 1];
  history_[0] = std::max(mean, 0.5);
  ++count_;
  // The frame `delay` before the newest one sets the next exposure: nothing until it exists.
  if (count_ <= p_.delay_frames) return;
  const double m = history_[p_.delay_frames];
  e_ = std::clamp(e_ * std::pow(p_.target / m, p_.loop_gain), p_.min, p_.max);
}

double swing_gain(const ExposureSwingParams& p, std::uint64_t seed, std::uint64_t sequence,
                  double t_s) {
  if (!(p.amplitude > 0)) return 1;
  if (p.period_s > 0) return 1 + p.amplitude * std::sin(2 * M_PI * t_s / p.period_s);
  Rng rng(derive_seed(seed, sequence));
  return 1 + p.amplitude * rng.uniform(-1, 1);
}

namespace {

/// Where the ray through the camera at `a` meets the ground, or a point 10 km along it.
Eigen::Vector3d scene_point(const geometry::Pose& a, const Eigen::Vector3d& ray_cam) {
  const Eigen::Vector3d d = a.linear() * ray_cam;
  const Eigen::Vector3d o = a.translation();
  if (d.z() > 1e-6 && o.z() < 0) {
    const double t = -o.z() / d.z();
    if (t < 1e4) return o + t * d;
  }
  return o + 1e4 * d;
}

template <typename Project>
double moved(const Eigen::Vector2d& px, const Eigen::Vector3d& ray_cam, const geometry::Pose& a,
             const geometry::Pose& b, Project project) {
  const Eigen::Vector3d p_b = b.inverse() * scene_point(a, ray_cam);
  const auto q = project(p_b);
  return q ? (*q - px).norm() : 0.0;
}

}  // namespace

double image_motion_px(const camera::PinholeCamera& c, const geometry::Pose& a,
                       const geometry::Pose& b) {
  double worst = 0;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector2d px((c.width - 1) * i / 4.0, (c.height - 1) * j / 4.0);
      worst = std::max(worst, moved(px, c.ray(px), a, b,
                                    [&](const Eigen::Vector3d& p) { return c.project(p); }));
    }
  }
  return worst;
}

double image_motion_px(const camera::OmniCamera& c, double inner_px, double outer_px,
                       const geometry::Pose& a, const geometry::Pose& b) {
  double worst = 0;
  for (int ring = 0; ring < 3; ++ring) {
    const double r = inner_px + (outer_px - inner_px) * ring / 2.0;
    for (int k = 0; k < 16; ++k) {
      const double phi = 2 * M_PI * k / 16;
      const Eigen::Vector2d px(c.cu + r * std::cos(phi), c.cv + r * std::sin(phi));
      const auto ray = c.lift(px);
      if (!ray) continue;
      worst = std::max(worst, moved(px, ray->normalized(), a, b,
                                    [&](const Eigen::Vector3d& p) { return c.project(p); }));
    }
  }
  return worst;
}

int motion_blur_samples(double motion_px) {
  if (!(motion_px >= 0.5)) return 1;
  return std::min(24, static_cast<int>(std::ceil(2 * motion_px)));
}

}  // namespace vireo::sim
