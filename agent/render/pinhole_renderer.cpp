#include "render/pinhole_renderer.h"

#include "render/sensor.h"
#include "render/targets.h"
#include "render/world_data.h"

#include <opencv2/imgproc.hpp>

#include <cassert>
#include <cmath>

namespace vireo::render {

struct PinholeRenderer::Impl {
  camera::PinholeCamera camera;
  World world;
  detail::RaySet rays;
};

PinholeRenderer::PinholeRenderer(const camera::PinholeCamera& camera, const World& world)
    : impl_(std::make_unique<Impl>(Impl{camera, world, {}})) {
  assert(camera.width > 0 && camera.height > 0 && camera.fu > 0 && camera.fv > 0);
  const int w = camera.width;
  const int h = camera.height;
  detail::RaySet& rays = impl_->rays;
  rays.resize(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const Eigen::Vector3d r = camera.ray({u, v});
      const double du = (camera.ray({u + 0.5, v}) - camera.ray({u - 0.5, v})).norm();
      const double dv = (camera.ray({u, v + 0.5}) - camera.ray({u, v - 0.5})).norm();
      rays.x[i] = static_cast<float>(r.x());
      rays.y[i] = static_cast<float>(r.y());
      rays.z[i] = static_cast<float>(r.z());
      rays.footprint[i] = static_cast<float>(std::sqrt(du * dv));
    }
  }
}

PinholeRenderer::~PinholeRenderer() = default;
PinholeRenderer::PinholeRenderer(PinholeRenderer&&) noexcept = default;
PinholeRenderer& PinholeRenderer::operator=(PinholeRenderer&&) noexcept = default;

const camera::PinholeCamera& PinholeRenderer::camera() const {
  return impl_->camera;
}

cv::Mat PinholeRenderer::render(const RenderState& state) const {
  cv::Mat out;
  render(state, out);
  return out;
}

void PinholeRenderer::render(const RenderState& state, cv::Mat& out) const {
  const Impl& m = *impl_;
  const int w = m.camera.width;
  const int h = m.camera.height;
  const detail::WorldData& wd = m.world.data();
  const std::size_t poses = state.exposure_world_T_camera.size();
  const int count = poses >= 2 ? static_cast<int>(poses) : 1;
  assert(count <= 256);
  cv::Mat pre = detail::scratch_image(1, h, w, CV_8UC3);
  cv::Mat sum;
  RenderState sub;
  for (int k = 0; k < count; ++k) {
    const RenderState* s = &state;
    if (count > 1) {
      if (k == 0) sub = state;
      sub.world_T_camera = state.exposure_world_T_camera[static_cast<std::size_t>(k)];
      s = &sub;
    }
    const detail::FrameParams fp = detail::make_frame(wd, s->world_T_camera.linear(),
                                                      s->world_T_camera.translation(), s->exposure);
    cv::Mat bgrx = detail::scratch_image(0, 1, static_cast<int>(m.rays.x.size()), CV_8UC4);
    detail::shade_bgrx_fn()(detail::make_kernel_input(wd, fp), detail::arrays(m.rays),
                            bgrx.ptr<std::uint32_t>());
    cv::cvtColor(cv::Mat(h, w, CV_8UC4, bgrx.data), pre, cv::COLOR_BGRA2BGR);
    detail::draw_targets(pre, m.camera, m.rays, wd, *s);
    if (count > 1) detail::average_into(sum, pre, k, count);
  }
  detail::apply_sensor(pre, out, state);
}

}  // namespace vireo::render
