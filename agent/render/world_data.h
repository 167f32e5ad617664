/// @file
/// Internal: the precomputed data of a World (textures, sky map, feature parameters) and the
/// per-frame parameters of the shading kernel. Not part of the public API.
#pragma once

#include "render/kernel_abi.h"
#include "render/world.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vireo::render::detail {

/// A square, periodic, power-of-two 8-bit texture of 1 or 2 interleaved channels with its mip
/// pyramid (levels 0..levels-1, at most 8). Rows carry a 4-byte apron (copies of the row's first
/// bytes) so that one unaligned 32-bit load fetches two horizontal neighbours.
struct LumMip {
  int log2n = 0;
  int levels = 0;
  int channels = 1;
  std::vector<std::uint8_t> data;  ///< + 4 bytes of padding at the end (empty when quads are used)
  std::array<std::int32_t, 8> offset{};
  /// Single-channel textures the kernel samples everywhere are stored as 2x2 quads instead: entry
  /// (x, y) of a level packs texels (x, y), (x+1, y), (x, y+1), (x+1, y+1) (wrapped) in bytes
  /// 0..3, so that one 32-bit gather fetches a bilinear footprint. Offsets in entries.
  std::vector<std::uint32_t> quads;
  std::array<std::int32_t, 8> quad_offset{};
  float texel_m = 1;     ///< level-0 texel size, metres
  float log2_texel = 0;  ///< log2(texel_m)
  float mean = 128;      ///< average texel value
  int size() const { return 1 << log2n; }
  int stride(int level) const { return channels * (size() >> level) + 4; }
  std::uint8_t at(int level, int x, int y, int channel = 0) const {
    return data[static_cast<std::size_t>(offset[level] + y * stride(level) + x * channels +
                                         channel)];
  }
};

inline constexpr int kMaterials = 8;

struct WorldData {
  WorldConfig config;
  std::uint32_t key = 0;  ///< from the seed; mixed into every hash

  // Lighting.
  float sun[3] = {0, 0, -1};     ///< towards the sun, world NED
  float ground_gain = 1;         ///< irradiance on the ground relative to the reference sun
  float sun_rgb[3] = {1, 1, 1};  ///< colour of sun light (warmer when low)

  // Fields: a brick-like grid of parcels, rotated.
  float parcel_cos = 1, parcel_sin = 0;
  float row_height_m = 70;
  float parcel_width_m[8] = {};  ///< the widths parcels take (per row, by hash)
  float border_width_m = 1.6f;
  float mat_r[kMaterials], mat_g[kMaterials], mat_b[kMaterials];
  float mat_mid[kMaterials], mat_fine[kMaterials];              ///< detail amplitudes
  float mat_stripe[kMaterials], mat_stripe_period[kMaterials];  ///< stripes (rows, furrows)

  // Roads: two families of parallel straight roads.
  float road_cos[2] = {1, 0}, road_sin[2] = {0, 1};
  float road_spacing_m[2] = {700, 900}, road_offset[2] = {0, 0}, road_half_width_m[2] = {3, 2};
  float road_r[2], road_g[2], road_b[2];

  // Scattered objects (trees, bushes, rocks): at most one per cell of a world-aligned periodic
  // grid; entry = type (2 bits: 0 none, 1 tree, 2 bush, 3 rock) | x (8) | y (8) | radius (8) |
  // shade (6), positions in 1/256 of the cell.
  float object_cell_m = 26;
  int objects_log2n = 8;
  std::vector<std::int32_t> objects;
  float object_radius_unit_m = 4.0f / 255;
  float object_height_m[8] = {};
  float object_rgb[8][3] = {};
  float shadow_dx = 0, shadow_dy = 0;  ///< ground shadow offset per metre of object height

  // Cloud shadows: offset from a ground point to the cloud-layer point on its way to the sun.
  float cloud_height_m = 1500;
  float cloud_shadow_dx = 0, cloud_shadow_dy = 0;
  float cloud_shadow_strength = 0.55f;

  // Haze.
  float inv_haze_m = 1.0f / 3000;
  float haze_rgb[3] = {158, 166, 176};
  float haze_sun_rgb[3] = {60, 50, 30};

  // Sun in the sky: disc, glare, halo (amplitudes, and sharpness in exp2(k (cos - 1))).
  float sun_disc = 6000, sun_disc_k = 90000;
  float sun_glare = 260, sun_glare_k = 90;
  float sun_halo = 45, sun_halo_k = 5;

  // Textures.
  LumMip tint;    ///< 2 channels: luminance (128 = 1.0) and hue (128 = 0), metres-scale texels
  LumMip mid;     ///< grass, soil clumps (cm to m)
  LumMip fine;    ///< gravel, stones (mm to cm), rotated by fine_cos/sin
  LumMip clouds;  ///< cloud density (0..255), level 0 only
  float fine_cos = 1, fine_sin = 0;
  int sky_n = 0;                   ///< octahedral upper-hemisphere map, sky_n x sky_n RGBA
  std::vector<std::uint32_t> sky;  ///< A = sun transmittance (0..255)
  std::vector<float> hills;        ///< skyline elevation per azimuth sample (rad)
};

/// Per-frame parameters of the kernel (float, ready to broadcast).
struct FrameParams {
  float R[9];                                          ///< world_R_camera, row-major
  float height_m;                                      ///< camera height above the ground (> 0)
  float cam_x, cam_y;                                  ///< camera position (north, east), metres
  float tint_x, tint_y, mid_x, mid_y, fine_x, fine_y;  ///< wrapped offsets
  float exposure;
};

FrameParams make_frame(const WorldData& w, const Eigen::Matrix3d& world_R_camera,
                       const Eigen::Vector3d& world_p_camera, double exposure);

/// Rays in the camera frame, structure of arrays, padded to a multiple of 16 (padding rays valid).
struct RaySet {
  std::vector<float> x, y, z, footprint;  ///< unit ray, angular pixel size (rad)
  std::size_t count = 0;                  ///< real rays (<= x.size())
  void resize(std::size_t n);
};

/// The kernel input for a frame of world w.
KernelInput make_kernel_input(const WorldData& w, const FrameParams& fp);

inline RayArrays arrays(const RaySet& r) {
  return {r.x.data(), r.y.data(), r.z.data(), r.footprint.data(), r.x.size()};
}

using ShadeBgrxFn = void (*)(const KernelInput&, const RayArrays&, std::uint32_t*);
using NoiseFn = void (*)(std::uint8_t*, std::size_t, std::uint64_t, double);
using Blur3Fn = void (*)(const std::uint8_t*, std::uint8_t*, int, int, int, int, std::uint8_t*);

/// The kernels of the active instruction set (render/kernel.h).
ShadeBgrxFn shade_bgrx_fn();
NoiseFn add_noise_fn();
Blur3Fn blur3_fn();

/// Builders (ground_textures.cpp, sky.cpp).
void build_ground(WorldData& w);
void build_sky(WorldData& w);

}  // namespace vireo::render::detail
