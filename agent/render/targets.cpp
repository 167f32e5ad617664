#include "render/targets.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace vireo::render::detail {
namespace {

using Eigen::Vector3d;

constexpr double kMarkHalf = 0.6;      // pad half size, m
constexpr double kCrossHalfLen = 0.5;  // cross arm half length, m
constexpr double kCrossHalfWidth = 0.1;
constexpr double kVanHalfLength = 2.5, kVanHalfWidth = 1.0, kVanHeight = 2.0;

using Vec3f = Eigen::Vector3f;

/// The van's paint at a local surface point p on the face with local normal axis/sign.
Vec3f van_albedo(const Vec3f& p, int axis, float sign) {
  const Vec3f white(236, 236, 232), glass(38, 46, 58), tyre(24, 24, 26), red(186, 38, 34),
      grey(118, 120, 124);
  if (axis == 2) {  // roof (sign -1; the floor is never seen): rails and panel seams
    if (std::abs(std::abs(p.y()) - 0.65f) < 0.05f) return grey;
    const float fx = p.x() + 10.0f - std::floor(p.x() + 10.0f);
    if (std::abs(fx - 0.5f) < 0.02f) return Vec3f(200, 200, 198);
    if (p.x() > 1.7f && p.x() < 2.3f && std::abs(p.y()) < 0.4f) return Vec3f(60, 64, 70);
    return white;
  }
  if (axis == 1) {  // sides
    for (const float wx : {-1.6f, 1.6f}) {
      const float dx = p.x() - wx, dz = p.z() + 0.35f;
      if (dx * dx + dz * dz < 0.36f * 0.36f) return tyre;
    }
    if (p.z() > -0.2f) return grey;
    if (p.x() > 1.55f && p.z() < -1.15f && p.z() > -1.85f) return glass;
    if (p.z() > -1.05f && p.z() < -0.85f) return red;
    if (std::abs(p.x() - 1.45f) < 0.015f) return grey;
    return white;
  }
  if (sign > 0) {  // front: windscreen, grille, lights
    if (p.z() < -1.15f && p.z() > -1.9f && std::abs(p.y()) < 0.88f) return glass;
    if (p.z() > -0.6f && p.z() < -0.3f && std::abs(p.y()) < 0.5f) return Vec3f(50, 52, 56);
    if (p.z() > -0.7f && p.z() < -0.5f && std::abs(p.y()) > 0.7f) return Vec3f(250, 230, 150);
    return white;
  }
  // rear: two doors
  if (std::abs(p.y()) < 0.02f) return grey;
  if (p.z() > -0.5f && p.z() < -0.3f && std::abs(p.y()) > 0.75f) return red;
  return white;
}

Vec3f mark_albedo(float lx, float ly) {
  const float ax = std::abs(lx), ay = std::abs(ly);
  const bool cross = (ax <= kCrossHalfWidth && ay <= kCrossHalfLen) ||
                     (ay <= kCrossHalfWidth && ax <= kCrossHalfLen);
  return cross ? Vec3f(236, 236, 230) : Vec3f(56, 58, 64);
}

struct TargetCtx {
  bool van = false;
  Eigen::Matrix3f local_R_cam;  ///< camera-frame ray -> target-local ray
  Vec3f o;                      ///< camera centre in the target's local frame
  Vec3f sun;                    ///< towards the sun, local frame
  /// Exposed colour = albedo .* gain[face] + offset (sun light, lambert per face, haze at the
  /// target's distance). Faces: 0..5 = axis * 2 + (sign > 0); 6 = the flat mark.
  Vec3f gain[7];
  Vec3f offset;
};

struct Sample {
  int kind = 0;  ///< 0: the rendered ground, 1: the ground in the van's shadow, 2: target colour
  Vec3f rgb = Vec3f::Zero();  ///< exposed colour (kind 2)
};

/// Slab test of a local-frame ray against the van's box; t > 0 of entry and the entry axis/sign.
bool hit_box_f(const Vec3f& o, const Vec3f& d, float& t_hit, int& axis, float& sign) {
  const float lo[3] = {-static_cast<float>(kVanHalfLength), -static_cast<float>(kVanHalfWidth),
                       -static_cast<float>(kVanHeight)};
  const float hi[3] = {static_cast<float>(kVanHalfLength), static_cast<float>(kVanHalfWidth), 0};
  float t0 = 1e-5f, t1 = 1e30f;
  axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12f) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    const float inv = 1.0f / d[i];
    float a = (lo[i] - o[i]) * inv;
    float b = (hi[i] - o[i]) * inv;
    float s = -1;
    if (a > b) {
      std::swap(a, b);
      s = 1;
    }
    if (a > t0) {
      t0 = a;
      axis = i;
      sign = s;
    }
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  t_hit = t0;
  return axis >= 0;
}

Sample sample(const TargetCtx& tc, const Vec3f& ray_cam) {
  const Vec3f d = tc.local_R_cam * ray_cam;
  Sample out;
  if (tc.van) {
    float t = 0, sign = 0;
    int axis = -1;
    if (hit_box_f(tc.o, d, t, axis, sign)) {
      const Vec3f p = tc.o + t * d;
      out.kind = 2;
      out.rgb = van_albedo(p, axis, sign).cwiseProduct(tc.gain[axis * 2 + (sign > 0)]) + tc.offset;
    } else if (d.z() > 0 && tc.sun.z() < 0) {
      const float tg = -tc.o.z() / d.z();
      const Vec3f g = tc.o + tg * d + Vec3f(0, 0, -1e-3f);
      float ts = 0, ss = 0;
      int as = -1;
      if (hit_box_f(g, tc.sun, ts, as, ss)) out.kind = 1;
    }
  } else if (d.z() > 0) {
    const float t = -tc.o.z() / d.z();
    const float gx = tc.o.x() + t * d.x(), gy = tc.o.y() + t * d.y();
    if (std::abs(gx) <= kMarkHalf && std::abs(gy) <= kMarkHalf) {
      out.kind = 2;
      out.rgb = mark_albedo(gx, gy).cwiseProduct(tc.gain[6]) + tc.offset;
    }
  }
  return out;
}

}  // namespace

void draw_targets(cv::Mat& bgr, const camera::PinholeCamera& cam, const RaySet& rays,
                  const WorldData& w, const RenderState& state) {
  if (state.targets.empty()) return;
  const Eigen::Matrix3d world_R_cam = state.world_T_camera.linear();
  const Vector3d c = state.world_T_camera.translation();
  const Eigen::Isometry3d cam_T_world = state.world_T_camera.inverse();
  const Vector3d sun(w.sun[0], w.sun[1], w.sun[2]);
  const Vector3d shadow_per_m(w.shadow_dx, w.shadow_dy, 0.0);
  const int W = cam.width, H = cam.height;
  auto ray_at = [&](int u, int v) {
    const std::size_t i = static_cast<std::size_t>(v) * W + u;
    return Eigen::Vector3f(rays.x[i], rays.y[i], rays.z[i]);
  };
  // A pixel ray, extrapolated linearly one pixel beyond the image border.
  auto ray_ext = [&](int u, int v) -> Eigen::Vector3f {
    if (u < 0) return 2 * ray_at(0, std::clamp(v, 0, H - 1)) - ray_at(1, std::clamp(v, 0, H - 1));
    if (u >= W)
      return 2 * ray_at(W - 1, std::clamp(v, 0, H - 1)) - ray_at(W - 2, std::clamp(v, 0, H - 1));
    if (v < 0) return 2 * ray_at(u, 0) - ray_at(u, 1);
    if (v >= H) return 2 * ray_at(u, H - 1) - ray_at(u, H - 2);
    return ray_at(u, v);
  };
  // The ray through a pixel corner (u - 0.5, v - 0.5): mean of the four pixel rays around it.
  auto corner_ray = [&](int u, int v) {
    return Eigen::Vector3f(
        0.25f * (ray_ext(u - 1, v - 1) + ray_ext(u, v - 1) + ray_ext(u - 1, v) + ray_ext(u, v)));
  };

  std::vector<Sample> corners;
  for (const Target& tg : state.targets) {
    TargetCtx tc;
    tc.van = tg.kind == Target::Kind::van;
    const Eigen::Matrix3d world_R_local =
        Eigen::AngleAxisd(tg.yaw_rad, Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d local_R_world = world_R_local.transpose();
    tc.local_R_cam = (local_R_world * world_R_cam).cast<float>();
    tc.o = (local_R_world * (c - tg.world_p_m)).cast<float>();
    tc.sun = (local_R_world * sun).cast<float>();
    {
      // Lighting and haze, constant over a target: fog at the distance of its centre.
      const double fog = std::exp(-(c - tg.world_p_m).norm() * w.inv_haze_m);
      const Vector3d sun_rgb(w.sun_rgb[0], w.sun_rgb[1], w.sun_rgb[2]);
      const Vector3d haze(w.haze_rgb[0], w.haze_rgb[1], w.haze_rgb[2]);
      for (int f = 0; f < 7; ++f) {
        Vector3d n = Vector3d::Zero();
        if (f < 6) n[f / 2] = (f & 1) ? 1.0 : -1.0;
        const double lambert =
            f < 6 ? 0.42 + 0.62 * std::max(0.0, (world_R_local * n).dot(sun)) : 1.0;
        tc.gain[f] = (sun_rgb * (lambert * w.ground_gain * fog * state.exposure)).cast<float>();
      }
      tc.offset = (haze * ((1 - fog) * state.exposure)).cast<float>();
    }
    // Screen-space bounds of the target (and the van's shadow).
    std::vector<Vector3d> pts;
    const double half = tc.van ? 1.0 : kMarkHalf;
    const double hl = tc.van ? kVanHalfLength : kMarkHalf;
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        const Vector3d foot = tg.world_p_m + world_R_local * Vector3d(sx * hl, sy * half, 0);
        pts.push_back(foot);
        if (tc.van) {
          pts.push_back(foot + Vector3d(0, 0, -kVanHeight));
          pts.push_back(foot + shadow_per_m * kVanHeight);
        }
      }
    }
    double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
    bool any_front = false, any_behind = false;
    for (const Vector3d& p : pts) {
      const Vector3d pc = cam_T_world * p;
      if (pc.z() <= 0.05) {
        any_behind = true;
        continue;
      }
      any_front = true;
      const auto px = cam.project(pc);
      u0 = std::min(u0, px->x());
      v0 = std::min(v0, px->y());
      u1 = std::max(u1, px->x());
      v1 = std::max(v1, px->y());
    }
    if (!any_front) continue;
    if (any_behind || cam.has_distortion()) {
      // Distortion can bend the box's edges outwards: be generous.
      const double mu = any_behind ? 1e9 : 0.1 * (u1 - u0) + 4;
      const double mv = any_behind ? 1e9 : 0.1 * (v1 - v0) + 4;
      u0 -= mu;
      u1 += mu;
      v0 -= mv;
      v1 += mv;
    }
    const int iu0 = static_cast<int>(std::max(0.0, std::floor(u0) - 2));
    const int iv0 = static_cast<int>(std::max(0.0, std::floor(v0) - 2));
    const int iu1 = static_cast<int>(std::min(W - 1.0, std::ceil(u1) + 2));
    const int iv1 = static_cast<int>(std::min(H - 1.0, std::ceil(v1) + 2));
    if (iu0 > iu1 || iv0 > iv1) continue;

    // Only pixels within (a dilated) projected convex hull of the target can change.
    const int cw = iu1 - iu0 + 2;
    const int ch = iv1 - iv0 + 2;
    cv::Mat hull_mask;
    if (!any_behind && !cam.has_distortion()) {
      std::vector<cv::Point> proj, hull;
      for (const Vector3d& p : pts) {
        const auto px = cam.project(cam_T_world * p);
        proj.emplace_back(static_cast<int>(std::lround(px->x())) - iu0,
                          static_cast<int>(std::lround(px->y())) - iv0);
      }
      cv::convexHull(proj, hull);
      hull_mask = cv::Mat::zeros(ch, cw, CV_8UC1);
      cv::fillConvexPoly(hull_mask, hull, 255);
      cv::dilate(hull_mask, hull_mask, cv::Mat(), cv::Point(-1, -1), 2);
    }
    // Quincunx supersampling: the pixel centre (weight 1/2) and its four corners (1/8 each),
    // the corners shared with the neighbours and computed on first use.
    corners.assign(static_cast<std::size_t>(cw) * ch, Sample{-1, {}});
    auto corner = [&](int i, int j) -> const Sample& {
      Sample& sm = corners[static_cast<std::size_t>(j) * cw + i];
      if (sm.kind < 0) sm = sample(tc, corner_ray(iu0 + i, iv0 + j));
      return sm;
    };
    for (int v = iv0; v <= iv1; ++v) {
      auto* row = bgr.ptr<cv::Vec3b>(v);
      const std::uint8_t* hm = hull_mask.empty() ? nullptr : hull_mask.ptr<std::uint8_t>(v - iv0);
      for (int u = iu0; u <= iu1; ++u) {
        if (hm && !hm[u - iu0]) continue;
        const Sample* q[5];
        q[0] = &corner(u - iu0, v - iv0);
        q[1] = &corner(u - iu0 + 1, v - iv0);
        q[2] = &corner(u - iu0, v - iv0 + 1);
        q[3] = &corner(u - iu0 + 1, v - iv0 + 1);
        const int k0 = q[0]->kind;
        const bool same = q[1]->kind == k0 && q[2]->kind == k0 && q[3]->kind == k0;
        // Corners all on the plain ground: the pixel is too (targets span several pixels).
        if (same && k0 == 0) continue;
        Sample centre;
        if (same && k0 == 1) {
          centre.kind = 1;  // wholly in the van's shadow
        } else if (same && k0 == 2) {
          // Inside the target: the corners' mean stands for the centre (a box filter).
          centre.kind = 2;
          centre.rgb = 0.25f * (q[0]->rgb + q[1]->rgb + q[2]->rgb + q[3]->rgb);
        } else {
          centre = sample(tc, ray_at(u, v));
        }
        q[4] = &centre;
        const cv::Vec3b e = row[u];
        const Eigen::Vector3f ex(e[2], e[1], e[0]);
        Eigen::Vector3f acc = Eigen::Vector3f::Zero();
        for (int s = 0; s < 5; ++s) {
          const float wgt = s == 4 ? 0.5f : 0.125f;
          const Sample& sm = *q[s];
          acc += wgt * (sm.kind == 2 ? sm.rgb : (sm.kind == 1 ? Eigen::Vector3f(ex * 0.55f) : ex));
        }
        row[u] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(acc.z()),
                           cv::saturate_cast<std::uint8_t>(acc.y()),
                           cv::saturate_cast<std::uint8_t>(acc.x()));
      }
    }
  }
}

}  // namespace vireo::render::detail
