#include "render/kernel.h"

#include "render/world_data.h"

#include <atomic>
#include <cmath>
#include <cstring>

namespace vireo::render {
namespace {

std::atomic<Kernel> g_requested{Kernel::automatic};

bool cpu_has_avx2() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

bool cpu_has_avx512() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace

void set_kernel(Kernel kernel) {
  g_requested.store(kernel, std::memory_order_relaxed);
}

Kernel active_kernel() {
  const Kernel k = g_requested.load(std::memory_order_relaxed);
  if (k == Kernel::portable) return Kernel::portable;
  if ((k == Kernel::automatic || k == Kernel::avx512) && cpu_has_avx512()) return Kernel::avx512;
  return cpu_has_avx2() ? Kernel::avx2 : Kernel::portable;
}

namespace detail {

ShadeBgrxFn shade_bgrx_fn() {
  switch (active_kernel()) {
    case Kernel::avx512:
      return &avx512::shade_bgrx;
    case Kernel::avx2:
      return &avx2::shade_bgrx;
    default:
      return &portable::shade_bgrx;
  }
}

NoiseFn add_noise_fn() {
  switch (active_kernel()) {
    case Kernel::avx512:
      return &avx512::add_noise;
    case Kernel::avx2:
      return &avx2::add_noise;
    default:
      return &portable::add_noise;
  }
}

Blur3Fn blur3_fn() {
  switch (active_kernel()) {
    case Kernel::avx512:
      return &avx512::blur3;
    case Kernel::avx2:
      return &avx2::blur3;
    default:
      return &portable::blur3;
  }
}

void RaySet::resize(std::size_t n) {
  count = n;
  const std::size_t padded = (n + 15) / 16 * 16;
  x.assign(padded, 0.0f);
  y.assign(padded, 0.0f);
  z.assign(padded, 1.0f);
  footprint.assign(padded, 0.001f);
}

namespace {
float wrap(double v, double period) {
  double r = std::fmod(v, period);
  if (r < 0) r += period;
  return static_cast<float>(r);
}
}  // namespace

FrameParams make_frame(const WorldData& w, const Eigen::Matrix3d& world_R_camera,
                       const Eigen::Vector3d& world_p_camera, double exposure) {
  FrameParams f{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f.R[r * 3 + c] = static_cast<float>(world_R_camera(r, c));
  }
  f.height_m = static_cast<float>(std::max(-world_p_camera.z(), 0.01));
  const double x = world_p_camera.x();
  const double y = world_p_camera.y();
  f.cam_x = static_cast<float>(x);
  f.cam_y = static_cast<float>(y);
  const double tint_p = w.tint.texel_m * w.tint.size();
  f.tint_x = wrap(x, tint_p);
  f.tint_y = wrap(y, tint_p);
  const double mid_p = static_cast<double>(w.mid.texel_m) * w.mid.size();
  f.mid_x = wrap(x, mid_p);
  f.mid_y = wrap(y, mid_p);
  const double fine_p = static_cast<double>(w.fine.texel_m) * w.fine.size();
  f.fine_x = wrap(x * w.fine_cos - y * w.fine_sin, fine_p);
  f.fine_y = wrap(x * w.fine_sin + y * w.fine_cos, fine_p);
  f.exposure = static_cast<float>(exposure);
  return f;
}

KernelInput make_kernel_input(const WorldData& w, const FrameParams& fp) {
  KernelInput c{};
  std::memcpy(c.R, fp.R, sizeof c.R);
  c.h = fp.height_m;
  c.cam_x = fp.cam_x;
  c.cam_y = fp.cam_y;
  c.exposure = fp.exposure;
  c.tint_x = fp.tint_x;
  c.tint_y = fp.tint_y;
  c.mid_x = fp.mid_x;
  c.mid_y = fp.mid_y;
  c.fine_x = fp.fine_x;
  c.fine_y = fp.fine_y;
  c.key = w.key;
  for (int i = 0; i < 3; ++i) {
    c.sun[i] = w.sun[i];
    c.sun_rgb[i] = w.sun_rgb[i];
    c.haze_rgb[i] = w.haze_rgb[i];
    c.haze_sun[i] = w.haze_sun_rgb[i];
  }
  c.ground_gain = w.ground_gain;
  c.pc = w.parcel_cos;
  c.ps = w.parcel_sin;
  c.row_h = w.row_height_m;
  c.inv_row_h = 1.0f / w.row_height_m;
  for (int i = 0; i < 8; ++i) {
    c.parcel_w[i] = w.parcel_width_m[i];
    c.parcel_inv_w[i] = 1.0f / w.parcel_width_m[i];
  }
  c.border_hw = 0.5f * w.border_width_m;
  for (int i = 0; i < 8; ++i) {
    c.mat_r[i] = w.mat_r[i];
    c.mat_g[i] = w.mat_g[i];
    c.mat_b[i] = w.mat_b[i];
    c.mat_mid[i] = w.mat_mid[i];
    c.mat_fine[i] = w.mat_fine[i];
    c.mat_stripe[i] = w.mat_stripe[i];
    c.mat_inv_period[i] = 1.0f / w.mat_stripe_period[i];
  }
  for (int k = 0; k < 2; ++k) {
    c.road_c[k] = w.road_cos[k];
    c.road_s[k] = w.road_sin[k];
    c.road_sp[k] = w.road_spacing_m[k];
    c.road_isp[k] = 1.0f / w.road_spacing_m[k];
    c.road_off[k] = w.road_offset[k];
    c.road_hw[k] = w.road_half_width_m[k];
    c.road_r[k] = w.road_r[k];
    c.road_g[k] = w.road_g[k];
    c.road_b[k] = w.road_b[k];
  }
  c.obj_cell = w.object_cell_m;
  c.obj_inv_cell = 1.0f / w.object_cell_m;
  c.shadow_dx = w.shadow_dx;
  c.shadow_dy = w.shadow_dy;
  c.scale = static_cast<float>(w.config.ground_texture_scale);
  c.obj_radius_unit = w.object_radius_unit_m;
  for (int i = 0; i < 8; ++i) {
    c.obj_height[i] = w.object_height_m[i];
    c.obj_r[i] = w.object_rgb[i][0];
    c.obj_g[i] = w.object_rgb[i][1];
    c.obj_b[i] = w.object_rgb[i][2];
  }
  c.objects = w.objects.data();
  c.obj_log2n = w.objects_log2n;
  c.haze_k = w.inv_haze_m * 1.4426950f;
  c.sun_disc = w.sun_disc;
  c.sun_disc_k = w.sun_disc_k;
  c.sun_glare = w.sun_glare;
  c.sun_glare_k = w.sun_glare_k;
  c.sun_halo = w.sun_halo;
  c.sun_halo_k = w.sun_halo_k;
  c.tint = w.tint.data.data();
  std::memcpy(c.tint_off, w.tint.offset.data(), sizeof c.tint_off);
  c.tint_log2n = w.tint.log2n;
  c.tint_levels = w.tint.levels;
  c.tint_inv_texel = 1.0f / w.tint.texel_m;
  c.tint_log2_texel = w.tint.log2_texel;
  c.mid = w.mid.quads.data();
  std::memcpy(c.mid_off, w.mid.quad_offset.data(), sizeof c.mid_off);
  c.mid_log2n = w.mid.log2n;
  c.mid_levels = w.mid.levels;
  c.mid_inv_texel = 1.0f / w.mid.texel_m;
  c.mid_log2_texel = w.mid.log2_texel;
  c.mid_mean = w.mid.mean;
  c.fine = w.fine.quads.data();
  std::memcpy(c.fine_off, w.fine.quad_offset.data(), sizeof c.fine_off);
  c.fine_log2n = w.fine.log2n;
  c.fine_levels = w.fine.levels;
  c.fine_inv_texel = 1.0f / w.fine.texel_m;
  c.fine_log2_texel = w.fine.log2_texel;
  c.fine_mean = w.fine.mean;
  c.fine_c = w.fine_cos;
  c.fine_s = w.fine_sin;
  c.sky = w.sky.data();
  c.sky_n = w.sky_n;
  return c;
}

}  // namespace detail
}  // namespace vireo::render
