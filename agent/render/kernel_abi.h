/// @file
/// Internal: the plain-data interface of the shading kernels. The kernel translation units are
/// compiled with different instruction sets and include nothing but this header and the C
/// library, so that no inline function of a shared header is ever emitted with AVX instructions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vireo::render::detail {

/// Everything the kernel reads for one frame: world constants, texture pointers, the camera.
struct KernelInput {
  float R[9];
  float h, cam_x, cam_y, exposure;
  float tint_x, tint_y, mid_x, mid_y, fine_x, fine_y;
  std::uint32_t key;
  float sun[3], sun_rgb[3], ground_gain;
  float pc, ps, row_h, inv_row_h, border_hw;
  float parcel_w[8], parcel_inv_w[8];  ///< parcel widths along a row (m) and their inverses
  float mat_r[8], mat_g[8], mat_b[8], mat_mid[8], mat_fine[8], mat_stripe[8], mat_inv_period[8];
  float road_c[2], road_s[2], road_sp[2], road_isp[2], road_off[2], road_hw[2];
  float road_r[2], road_g[2], road_b[2];
  float obj_cell, obj_inv_cell, shadow_dx, shadow_dy, scale, obj_radius_unit;
  float obj_height[8], obj_r[8], obj_g[8], obj_b[8];  ///< by type (0 = none)
  const std::int32_t* objects;                        ///< 2^obj_log2n squared cells
  int obj_log2n;
  float haze_k, haze_rgb[3], haze_sun[3];
  float sun_disc, sun_disc_k, sun_glare, sun_glare_k, sun_halo, sun_halo_k;
  // Textures.
  const std::uint8_t* tint;
  std::int32_t tint_off[8];
  int tint_log2n, tint_levels;
  float tint_inv_texel, tint_log2_texel;
  const std::uint32_t* mid;  ///< 2x2 quads
  std::int32_t mid_off[8];
  int mid_log2n, mid_levels;
  float mid_inv_texel, mid_log2_texel, mid_mean;
  const std::uint32_t* fine;  ///< 2x2 quads
  std::int32_t fine_off[8];
  int fine_log2n, fine_levels;
  float fine_inv_texel, fine_log2_texel, fine_mean, fine_c, fine_s;
  const std::uint32_t* sky;
  int sky_n;
};

/// Camera-frame rays, structure of arrays; n is a multiple of 16.
struct RayArrays {
  const float* x;
  const float* y;
  const float* z;
  const float* footprint;  ///< angular pixel size, rad
  std::size_t n;
};

#define VIREO_KERNEL_ENTRY_POINTS                                                               \
  void shade_bgrx(const KernelInput& in, const RayArrays& rays, std::uint32_t* out);            \
  void shade_rgb(const KernelInput& in, const RayArrays& rays, float* r, float* g, float* b);   \
  void add_noise(std::uint8_t* data, std::size_t n, std::uint64_t seed, double sigma);          \
  void blur3(const std::uint8_t* src, std::uint8_t* dst, int width, int height, int k0, int k1, \
             std::uint8_t* scratch);

namespace portable {
VIREO_KERNEL_ENTRY_POINTS
}
namespace avx2 {
VIREO_KERNEL_ENTRY_POINTS
}
namespace avx512 {
VIREO_KERNEL_ENTRY_POINTS
}

#undef VIREO_KERNEL_ENTRY_POINTS

}  // namespace vireo::render::detail
