#include "render/omni_renderer.h"

#include "render/sensor.h"
#include "render/world_data.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>
#include <optional>

namespace vireo::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Run {
  int row, u0, len;
  std::size_t offset;  ///< into the compact ray order
};

struct Fixed {
  std::size_t index;  ///< pixel index (row-major)
  float b, g, r;      ///< radiance before exposure
};

struct Span {
  int row, u0, len;
};

double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 2 * kPi);
  if (d > kPi) d -= 2 * kPi;
  if (d < -kPi) d += 2 * kPi;
  return std::abs(d);
}

}  // namespace

struct OmniRenderer::Impl {
  camera::OmniCamera camera;
  World world;
  OmniRig rig;
  cv::Mat mask;
  detail::RaySet rays;        ///< the pixels that see the world, row-major order
  std::vector<Run> runs;      ///< where they are in the image
  std::vector<Fixed> fixed;   ///< struts (and ring pixels without a ray)
  std::vector<Span> outside;  ///< rim and centre: black
};

OmniRenderer::OmniRenderer(const camera::OmniCamera& camera, const World& world, OmniRig rig)
    : impl_(std::make_unique<Impl>()) {
  assert(camera.width > 0 && camera.height > 0);
  assert(rig.rim_radius_px >= 0 && rig.centre_radius_px >= 0);
  Impl& m = *impl_;
  m.camera = camera;
  m.world = world;
  m.rig = std::move(rig);
  const int w = camera.width;
  const int h = camera.height;
  m.mask = cv::Mat::zeros(h, w, CV_8UC1);
  std::vector<Eigen::Vector3f> ray, foot;
  std::vector<float> fp;
  auto footprint = [&](double u, double v, const Eigen::Vector3d& r) {
    double du = 0, dv = 0;
    const auto a = camera.lift({u + 0.5, v}), b = camera.lift({u - 0.5, v});
    const auto c = camera.lift({u, v + 0.5}), d = camera.lift({u, v - 0.5});
    du = (a && b) ? (*a - *b).norm() : 2 * ((a ? *a : *b) - r).norm();
    dv = (c && d) ? (*c - *d).norm() : 2 * ((c ? *c : *d) - r).norm();
    return std::sqrt(du * dv);
  };
  std::vector<std::array<float, 4>> active;
  const double rim2 = m.rig.rim_radius_px * m.rig.rim_radius_px;
  const double centre2 = m.rig.centre_radius_px * m.rig.centre_radius_px;
  for (int v = 0; v < h; ++v) {
    int run_start = -1;
    int ring_start = -1;
    auto close_run = [&](int u_end) {
      if (run_start >= 0) {
        m.runs.push_back({v, run_start, u_end - run_start, active.size() - (u_end - run_start)});
        run_start = -1;
      }
    };
    int out_start = 0;
    for (int u = 0; u <= w; ++u) {
      bool in_ring = false, sees = false;
      std::optional<Eigen::Vector3d> r;
      if (u < w) {
        const double du = u - camera.cu, dv = v - camera.cv;
        const double d2 = du * du + dv * dv;
        in_ring = d2 <= rim2 && d2 >= centre2;
        if (in_ring) r = camera.lift({u, v});
        if (r) {
          const double az = std::atan2(r->y(), r->x());
          double strut = 1e9;
          for (const double s : m.rig.strut_azimuths_rad)
            strut = std::min(strut, angle_diff(az, s));
          if (strut > m.rig.strut_half_width_rad) {
            sees = true;
          } else {
            // A dark, slightly rounded metal tube: brighter along its middle.
            const double x = strut / std::max(m.rig.strut_half_width_rad, 1e-9);
            const double k = 1 - x * x;
            const double rad = std::sqrt(du * du + dv * dv) / std::max(m.rig.rim_radius_px, 1.0);
            const float base = static_cast<float>(22 + 30 * k + 10 * rad);
            m.fixed.push_back(
                {static_cast<std::size_t>(v) * w + u, base * 1.05f, base, base * 0.95f});
          }
        } else if (in_ring) {
          m.fixed.push_back({static_cast<std::size_t>(v) * w + u, 0, 0, 0});
        }
      }
      if (sees) {
        if (run_start < 0) run_start = u;
        m.mask.at<std::uint8_t>(v, u) = 255;
        active.push_back({static_cast<float>(r->x()), static_cast<float>(r->y()),
                          static_cast<float>(r->z()), static_cast<float>(footprint(u, v, *r))});
      } else {
        close_run(u);
      }
      if (in_ring && ring_start < 0) {
        if (u > out_start) m.outside.push_back({v, out_start, u - out_start});
        ring_start = u;
      }
      if (!in_ring && ring_start >= 0) {
        out_start = u;
        ring_start = -1;
      }
    }
    if (ring_start < 0 && w > out_start) m.outside.push_back({v, out_start, w - out_start});
  }
  m.rays.resize(active.size());
  for (std::size_t i = 0; i < active.size(); ++i) {
    m.rays.x[i] = active[i][0];
    m.rays.y[i] = active[i][1];
    m.rays.z[i] = active[i][2];
    m.rays.footprint[i] = active[i][3];
  }
}

OmniRenderer::~OmniRenderer() = default;
OmniRenderer::OmniRenderer(OmniRenderer&&) noexcept = default;
OmniRenderer& OmniRenderer::operator=(OmniRenderer&&) noexcept = default;

const cv::Mat& OmniRenderer::mask() const {
  return impl_->mask;
}
const camera::OmniCamera& OmniRenderer::camera() const {
  return impl_->camera;
}
const OmniRig& OmniRenderer::rig() const {
  return impl_->rig;
}

cv::Mat OmniRenderer::render(const RenderState& state) const {
  cv::Mat out;
  render(state, out);
  return out;
}

void OmniRenderer::render(const RenderState& state, cv::Mat& out) const {
  const Impl& m = *impl_;
  const int w = m.camera.width;
  const int h = m.camera.height;
  const detail::WorldData& wd = m.world.data();
  const std::size_t poses = state.exposure_world_T_camera.size();
  const int count = poses >= 2 ? static_cast<int>(poses) : 1;
  assert(count <= 256);
  cv::Mat pre = detail::scratch_image(1, h, w, CV_8UC3);
  cv::Mat sum;
  for (int k = 0; k < count; ++k) {
    const geometry::Pose& pose = count > 1
                                     ? state.exposure_world_T_camera[static_cast<std::size_t>(k)]
                                     : state.world_T_camera;
    const detail::FrameParams fp =
        detail::make_frame(wd, pose.linear(), pose.translation(), state.exposure);
    cv::Mat compact =
        detail::scratch_image(0, 1, std::max<int>(8, static_cast<int>(m.rays.x.size())), CV_8UC4);
    if (m.rays.count > 0)
      detail::shade_bgrx_fn()(detail::make_kernel_input(wd, fp), detail::arrays(m.rays),
                              compact.ptr<std::uint32_t>());
    const std::uint8_t* src = compact.data;
    for (const Span& s : m.outside)
      std::memset(pre.ptr<std::uint8_t>(s.row) + 3 * s.u0, 0, 3 * s.len);
    for (const Run& r : m.runs) {
      std::uint8_t* dst = pre.ptr<std::uint8_t>(r.row) + 3 * r.u0;
      const std::uint8_t* s = src + 4 * r.offset;
      for (int k2 = 0; k2 < r.len; ++k2) {
        dst[3 * k2] = s[4 * k2];
        dst[3 * k2 + 1] = s[4 * k2 + 1];
        dst[3 * k2 + 2] = s[4 * k2 + 2];
      }
    }
    const float e = static_cast<float>(state.exposure);
    for (const Fixed& f : m.fixed) {
      std::uint8_t* p = pre.data + 3 * f.index;
      p[0] = cv::saturate_cast<std::uint8_t>(f.b * e);
      p[1] = cv::saturate_cast<std::uint8_t>(f.g * e);
      p[2] = cv::saturate_cast<std::uint8_t>(f.r * e);
    }
    if (count > 1) detail::average_into(sum, pre, k, count);
  }
  detail::apply_sensor(pre, out, state);
  for (const Span& s : m.outside)
    std::memset(out.ptr<std::uint8_t>(s.row) + 3 * s.u0, 0, 3 * s.len);
}

}  // namespace vireo::render
