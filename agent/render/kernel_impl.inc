// The shading kernel, VL rays at a time on GCC/Clang vector types, plus the sensor noise and the
// 3-tap blur. Included by kernel_portable.cpp (baseline ISA, 8 lanes), kernel_avx2.cpp (-mavx2,
// 8 lanes) and kernel_avx512.cpp (-mavx512f -mavx512bw, 16 lanes), each inside its own namespace,
// with VIREO_KERNEL_ISA 0, 1, 2 and VIREO_KERNEL_LANES. All compile the same arithmetic without
// FMA contraction (-ffp-contract=off) and without approximate instructions (no rcp/rsqrt), so
// they give the same bits; only gathers, table lookups and square roots have ISA-specific forms,
// all exact. Every shortcut taken for a whole batch (a skipped feature, a scalar load instead of
// a gather) gives exactly what the general path would, so the lane count does not matter either.

namespace {

// VL lanes: 8 for the portable and AVX2 kernels, 16 for AVX-512.
constexpr int VL = VIREO_KERNEL_LANES;
constexpr std::uint64_t kAllLanes = (std::uint64_t{1} << VL) - 1;

typedef float vf __attribute__((vector_size(4 * VL)));
typedef std::int32_t vi __attribute__((vector_size(4 * VL)));
typedef std::uint32_t vu __attribute__((vector_size(4 * VL)));

#define VI static inline __attribute__((always_inline))

VI vf splat(float v) {
  return vf{} + v;
}
VI vi isplat(std::int32_t v) {
  return vi{} + v;
}
VI vf load(const float* p) {
  vf v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
VI void store(float* p, vf v) {
  std::memcpy(p, &v, sizeof v);
}
VI vf vmin(vf a, vf b) {
  return a < b ? a : b;
}
VI vf vmax(vf a, vf b) {
  return a > b ? a : b;
}
VI vi imin(vi a, vi b) {
  return a < b ? a : b;
}
VI vi imax(vi a, vi b) {
  return a > b ? a : b;
}
VI vf clamp01(vf x) {
  return vmin(vmax(x, splat(0.0f)), splat(1.0f));
}
VI vf vabs(vf x) {
  return (vf)((vi)x & 0x7fffffff);
}
VI vi trunc_i(vf x) {
  return __builtin_convertvector(x, vi);
}
VI vf to_f(vi x) {
  return __builtin_convertvector(x, vf);
}
/// floor for |x| < 2^31.
VI vi ifloor(vf x) {
  const vi t = trunc_i(x);
  return to_f(t) > x ? t - 1 : t;
}
VI vf lerp(vf a, vf b, vf t) {
  return a + (b - a) * t;
}
VI vf vsqrt(vf x) {
#if VIREO_KERNEL_ISA == 2
  return (vf)_mm512_sqrt_ps((__m512)x);
#elif VIREO_KERNEL_ISA == 1
  return (vf)_mm256_sqrt_ps((__m256)x);
#else
  vf r;
  for (int i = 0; i < VL; ++i) r[i] = std::sqrt(x[i]);
  return r;
#endif
}
VI vi gather(const std::int32_t* base, vi idx) {
#if VIREO_KERNEL_ISA == 2
  return (vi)_mm512_i32gather_epi32((__m512i)idx, base, 4);
#elif VIREO_KERNEL_ISA == 1
  return (vi)_mm256_i32gather_epi32(base, (__m256i)idx, 4);
#else
  vi r;
  for (int i = 0; i < VL; ++i) r[i] = base[idx[i]];
  return r;
#endif
}
/// Four bytes starting at byte offset idx (little-endian): texels idx and idx + 1 in bytes 0, 1.
VI vi gather_bytes(const std::uint8_t* base, vi idx) {
#if VIREO_KERNEL_ISA == 2
  return (vi)_mm512_i32gather_epi32((__m512i)idx, base, 1);
#elif VIREO_KERNEL_ISA == 1
  return (vi)_mm256_i32gather_epi32(reinterpret_cast<const int*>(base), (__m256i)idx, 1);
#else
  vi r;
  for (int i = 0; i < VL; ++i) {
    std::int32_t v;  // clang takes no address of a vector element
    std::memcpy(&v, base + idx[i], 4);
    r[i] = v;
  }
  return r;
#endif
}
/// table[idx] for an 8-entry table, idx in 0..7.
VI vf lut8(const float* table, vi idx) {
#if VIREO_KERNEL_ISA == 2
  return (vf)_mm512_permutexvar_ps((__m512i)idx, _mm512_castps256_ps512(_mm256_loadu_ps(table)));
#elif VIREO_KERNEL_ISA == 1
  return (vf)_mm256_permutevar8x32_ps(_mm256_loadu_ps(table), (__m256i)idx);
#else
  vf r;
  for (int i = 0; i < VL; ++i) r[i] = table[idx[i]];
  return r;
#endif
}
VI vi lut8i(const std::int32_t* table, vi idx) {
#if VIREO_KERNEL_ISA == 2
  return (vi)_mm512_permutexvar_epi32(
      (__m512i)idx,
      _mm512_castsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(table))));
#elif VIREO_KERNEL_ISA == 1
  return (vi)_mm256_permutevar8x32_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(table)), (__m256i)idx);
#else
  vi r;
  for (int i = 0; i < VL; ++i) r[i] = table[idx[i]];
  return r;
#endif
}
/// Bit i set when lane i of the mask is true.
VI std::uint64_t movemask(vi m) {
#if VIREO_KERNEL_ISA == 2
  return _mm512_cmplt_epi32_mask((__m512i)m, _mm512_setzero_si512());
#elif VIREO_KERNEL_ISA == 1
  return static_cast<std::uint64_t>(_mm256_movemask_ps((__m256)m));
#else
  std::uint64_t r = 0;
  for (int i = 0; i < VL; ++i) r |= static_cast<std::uint64_t>(m[i] != 0) << i;
  return r;
#endif
}
/// 2^x for x <= 0 (clamped at -125), relative error < 2e-5.
VI vf vexp2(vf x) {
  x = vmax(x, splat(-125.0f));
  const vi fl = ifloor(x);
  const vf f = x - to_f(fl);
  const vf p = 1.0f + f * (0.6931472f + f * (0.2402265f + f * (0.05550411f + f * 0.009618129f)));
  return (vf)((vi)p + (fl << 23));
}
/// log2(x) for x > 0, absolute error < 0.09 (exponent plus linear mantissa).
VI vf vlog2_rough(vf x) {
  return to_f((vi)x) * (1.0f / 8388608.0f) - 127.0f;
}
VI vu vhash2(vi x, vi y, std::uint32_t key) {
  vu h = ((vu)x * 0x9E3779B1u) ^ ((vu)y * 0x85EBCA77u) ^ key;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  return h;
}
VI vf vunit(vu h) {
  return to_f((vi)(h >> 8)) * (1.0f / 16777216.0f);
}
VI vf fract(vf x) {
  return x - to_f(ifloor(x));
}
/// Box filter of width f (1/f = inv_f) over a bar of half width hw, at distance a from its axis.
VI vf bar_coverage(vf a, vf hw, vf f, vf inv_f) {
  const vf hf = f * 0.5f;
  const vf hi = vmin(a + hf, hw);
  const vf lo = vmax(a - hf, -hw);
  return clamp01((hi - lo) * inv_f);
}
/// Approximate coverage of a pixel of width f by a disc of radius r at distance d.
VI vf disc_coverage(vf d, vf r, vf inv_f) {
  const vf k = clamp01(r * inv_f * 1.7f);
  return clamp01((r - d) * inv_f + 0.5f) * k * k;
}

using Consts = KernelInput;

/// Scalar twin of vhash2.
inline std::uint32_t hash2s(std::uint32_t x, std::uint32_t y, std::uint32_t key) {
  std::uint32_t h = (x * 0x9E3779B1u) ^ (y * 0x85EBCA77u) ^ key;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}

/// How far the footprint is beyond a pyramid's last level: >= 1 means the texture's mean.
VI vf lum_fade(float log2_texel, int levels, vf lf) {
  return (lf - log2_texel + 0.5f) - static_cast<float>(levels);
}

/// Bilinear sample of a luminance mip pyramid at level-0 texel coordinates (u, v), at the level
/// picked from the footprint (log2 metres), faded to the mean beyond the last level. Returns the
/// texel value / 128 (1.0 = neutral).
VI vf sample_lum(const std::uint32_t* quads, const std::int32_t* off, int log2n, int levels,
                 float log2_texel, float mean, vf u, vf v, vf lf) {
  const vf lev_f = lf - log2_texel + 0.5f;
  const vi lev = imin(imax(ifloor(lev_f), isplat(0)), isplat(levels - 1));
  const vf fade = lum_fade(log2_texel, levels, lf);
  const vf scale = (vf)((isplat(127) - lev) << 23);  // 2^-lev
  const vf us = u * scale - 0.5f;
  const vf vs = v * scale - 0.5f;
  const vi iu = ifloor(us);
  const vi iv = ifloor(vs);
  const vf fu = us - to_f(iu);
  const vf fv = vs - to_f(iv);
  const vi shift = isplat(log2n) - lev;
  const vi mask = (isplat(1) << shift) - 1;
  const vi q = gather(reinterpret_cast<const std::int32_t*>(quads),
                      lut8i(off, lev) + ((iv & mask) << shift) + (iu & mask));
  const vf top = lerp(to_f(q & 255), to_f((q >> 8) & 255), fu);
  const vf bot = lerp(to_f((q >> 16) & 255), to_f((vi)((vu)q >> 24)), fu);
  const vf val = fade >= 1.0f ? splat(mean) : lerp(lerp(top, bot, fv), splat(mean), clamp01(fade));
  return val * (1.0f / 128.0f);
}

struct Rgb {
  vf r, g, b;
};

VI Rgb unpack_rgb(vi p) {
  return {to_f(p & 255), to_f((p >> 8) & 255), to_f((p >> 16) & 255)};
}

/// Bilinear sample of the two-channel tint pyramid (luminance, hue; 128 = neutral), at the level
/// picked from the footprint: returns (lum / 128, (hue - 128) / 128).
VI void sample_tint(const Consts& c, vf u, vf v, vf lf, vf& lum, vf& hue) {
  const vf lev_f = lf - c.tint_log2_texel + 0.5f;
  const vi lev = imin(imax(ifloor(lev_f), isplat(0)), isplat(c.tint_levels - 1));
  const vf scale = (vf)((isplat(127) - lev) << 23);
  const vf us = u * scale - 0.5f;
  const vf vs = v * scale - 0.5f;
  const vi iu = ifloor(us);
  const vi iv = ifloor(vs);
  const vf fu = us - to_f(iu);
  const vf fv = vs - to_f(iv);
  const vi n = isplat(1 << c.tint_log2n) >> lev;
  const vi mask = n - 1;
  const vi stride = 2 * n + 4;
  vi r0, r1;
  const std::int32_t iu0 = iu[0], iv0 = iv[0], lev0 = lev[0];
  if (!movemask((iu != iu0) | (iv != iv0) | (lev != lev0))) {
    // All lanes between the same four texels (the tint's texels are metres wide): two loads
    // instead of two gathers, the same values.
    const std::int32_t n0 = (1 << c.tint_log2n) >> lev0;
    const std::int32_t b0 = c.tint_off[lev0] + 2 * (iu0 & (n0 - 1));
    std::int32_t w0, w1;
    std::memcpy(&w0, c.tint + b0 + (iv0 & (n0 - 1)) * (2 * n0 + 4), 4);
    std::memcpy(&w1, c.tint + b0 + ((iv0 + 1) & (n0 - 1)) * (2 * n0 + 4), 4);
    r0 = isplat(w0);
    r1 = isplat(w1);
  } else {
    const vi base = lut8i(c.tint_off, lev) + 2 * (iu & mask);
    r0 = gather_bytes(c.tint, base + (iv & mask) * stride);
    r1 = gather_bytes(c.tint, base + ((iv + 1) & mask) * stride);
  }
  const vf l = lerp(lerp(to_f(r0 & 255), to_f((r0 >> 16) & 255), fu),
                    lerp(to_f(r1 & 255), to_f((r1 >> 16) & 255), fu), fv);
  const vf h = lerp(lerp(to_f((r0 >> 8) & 255), to_f((vi)((vu)r0 >> 24)), fu),
                    lerp(to_f((r1 >> 8) & 255), to_f((vi)((vu)r1 >> 24)), fu), fv);
  lum = l * (1.0f / 128.0f);
  hue = (h - 128.0f) * (1.0f / 128.0f);
}

/// Distance from (x, y) to the nearest road of family k.
VI vf road_distance(const Consts& c, int k, vf x, vf y) {
  const vf e = (x * c.road_c[k] + y * c.road_s[k]) * c.road_isp[k] + c.road_off[k];
  return vabs(fract(e) - 0.5f) * c.road_sp[k];
}

/// Ground radiance at hit points. (x, y): absolute hit (north, east); (rx, ry): hit relative to
/// the camera; t: distance; f, lf: footprint (m) and its log2; sd: cos(angle to the sun).
VI Rgb shade_ground(const Consts& c, vf x, vf y, vf rx, vf ry, vf t, vf f, vf lf, vf sd) {
  const vf inv_f = 1.0f / f;
  // Fields: rows of parcels of varying width, in a rotated grid.
  const vf pu = x * c.pc + y * c.ps;
  const vf pv = y * c.pc - x * c.ps;
  const vf rowf = pv * c.inv_row_h;
  const vi row = ifloor(rowf);
  const vf fv = rowf - to_f(row);
  const vu hr = vhash2(row, isplat(0x51ed), c.key);
  const vi wk = (vi)((hr >> 8) & 7u);
  const vf width = lut8(c.parcel_w, wk);
  const vf colf = pu * lut8(c.parcel_inv_w, wk) + vunit(hr * 0x68E31DA4u);
  const vi col = ifloor(colf);
  const vf fu = colf - to_f(col);
  const vu hf = vhash2(col, row, c.key);
  const vi mat = (vi)(hf & 7u);
  const vf du = vmin(fu, 1.0f - fu) * width;
  const vf dv = vmin(fv, 1.0f - fv) * c.row_h;
  const vf dborder = vmin(du, dv);
  const vf bright = 0.86f + 0.28f * to_f((vi)((hf >> 3) & 255u)) * (1.0f / 255.0f);
  // Stripes (crop rows, furrows, mowing) along one of the parcel's axes; faded out once the
  // footprint reaches half a period (the average is the unstriped colour).
  const vf inv_period = lut8(c.mat_inv_period, mat);
  const vf stripe_amp = lut8(c.mat_stripe, mat) * clamp01(1.0f - 2.0f * f * inv_period);
  vf stripe = splat(1.0f);
  if (movemask(stripe_amp > 0.0f)) {
    const vf q = ((hf & 2048u) != 0 ? pu : pv) * inv_period;
    const vf tri = vabs(2.0f * fract(q) - 1.0f);
    stripe = 1.0f + stripe_amp * (2.0f * tri - 1.0f);
  }
  vf tl, th;
  sample_tint(c, (c.tint_x + rx) * c.tint_inv_texel, (c.tint_y + ry) * c.tint_inv_texel, lf, tl,
              th);
  const Rgb tint{tl * (1.0f + 0.8f * th), tl * (1.0f + 0.1f * th), tl * (1.0f - 0.5f * th)};
  const vf k = bright * stripe;
  vf R = lut8(c.mat_r, mat) * k * tint.r;
  vf G = lut8(c.mat_g, mat) * k * tint.g;
  vf B = lut8(c.mat_b, mat) * k * tint.b;
  vf amp_mid = lut8(c.mat_mid, mat);
  vf amp_fine = lut8(c.mat_fine, mat);
  // Field borders: hedges (dark), grass strips (light) or none, per row.
  const vu btype = (hr >> 20) & 3u;
  const vf bhw =
      (btype == 3u) ? splat(0.0f) : (btype == 2u ? c.border_hw * 0.6f : splat(c.border_hw));
  if (movemask(dborder < bhw + 0.5f * f)) {
    const vf cb = bar_coverage(dborder, bhw, f, inv_f);
    const vi hedge = btype != 2u;
    R = lerp(R, (hedge ? splat(58.0f) : splat(112.0f)) * tint.r, cb);
    G = lerp(G, (hedge ? splat(78.0f) : splat(130.0f)) * tint.g, cb);
    B = lerp(B, (hedge ? splat(46.0f) : splat(76.0f)) * tint.b, cb);
    amp_mid = lerp(amp_mid, splat(0.9f), cb);
  }
  // Roads: asphalt (family 0, dashed centre line), gravel (family 1).
  for (int r = 0; r < 2; ++r) {
    const vf dd = road_distance(c, r, x, y);
    // Beyond half a footprint from the road's edge its coverage is exactly 0.
    if (!movemask(dd < c.road_hw[r] + 0.5f * f)) continue;
    const vf cr = bar_coverage(dd, splat(c.road_hw[r]), f, inv_f);
    R = lerp(R, splat(c.road_r[r]), cr);
    G = lerp(G, splat(c.road_g[r]), cr);
    B = lerp(B, splat(c.road_b[r]), cr);
    amp_mid = lerp(amp_mid, splat(r == 0 ? 0.25f : 0.5f), cr);
    amp_fine = lerp(amp_fine, splat(r == 0 ? 0.35f : 1.0f), cr);
    if (r == 0) {
      const vf along = (y * c.road_c[0] - x * c.road_s[0]) * (1.0f / 6.0f);
      const vf dash = f > 3.0f ? splat(0.5f) : (fract(along) < 0.5f ? splat(1.0f) : splat(0.0f));
      const vf cl = bar_coverage(dd, splat(0.075f * c.scale), f, inv_f) * dash;
      R = lerp(R, splat(222.0f), cl);
      G = lerp(G, splat(222.0f), cl);
      B = lerp(B, splat(212.0f), cl);
    }
  }
  // Detail: grass/soil (mid) and gravel (fine), mip-mapped by footprint.
  const vf mid =
      movemask(lum_fade(c.mid_log2_texel, c.mid_levels, lf) < 1.0f)
          ? sample_lum(c.mid, c.mid_off, c.mid_log2n, c.mid_levels, c.mid_log2_texel, c.mid_mean,
                       (c.mid_x + rx) * c.mid_inv_texel, (c.mid_y + ry) * c.mid_inv_texel, lf)
          : splat(c.mid_mean * (1.0f / 128.0f));
  const vf frx = rx * c.fine_c - ry * c.fine_s;
  const vf fry = rx * c.fine_s + ry * c.fine_c;
  const vf fine =
      movemask(lum_fade(c.fine_log2_texel, c.fine_levels, lf) < 1.0f)
          ? sample_lum(c.fine, c.fine_off, c.fine_log2n, c.fine_levels, c.fine_log2_texel,
                       c.fine_mean, (c.fine_x + frx) * c.fine_inv_texel,
                       (c.fine_y + fry) * c.fine_inv_texel, lf)
          : splat(c.fine_mean * (1.0f / 128.0f));
  const vf detail = (1.0f + amp_mid * (mid - 1.0f)) * (1.0f + amp_fine * (fine - 1.0f));
  R *= detail;
  G *= detail;
  B *= detail;
  // Scattered objects: at most one per cell (tree, bush or rock), from a periodic table built
  // with the world (type, place in the cell, radius, shade), with its shadow.
  {
    const vi ci = ifloor(x * c.obj_inv_cell);
    const vi cj = ifloor(y * c.obj_inv_cell);
    const std::int32_t m = (1 << c.obj_log2n) - 1;
    const vi idx = ((cj & m) << c.obj_log2n) + (ci & m);
    const std::int32_t idx0 = idx[0];
    const vi e = movemask(idx != idx0) ? gather(c.objects, idx) : isplat(c.objects[idx0]);
    const vi type = e & 3;
    if (movemask(type != 0)) {
      const vf ox = (to_f(ci) + (to_f((e >> 2) & 255) + 0.5f) * (1.0f / 256.0f)) * c.obj_cell;
      const vf oy = (to_f(cj) + (to_f((e >> 10) & 255) + 0.5f) * (1.0f / 256.0f)) * c.obj_cell;
      const vf radius = to_f((e >> 18) & 255) * c.obj_radius_unit;
      const vf height = lut8(c.obj_height, type);
      const vf ex = x - ox;
      const vf ey = y - oy;
      const vf sx = ex - c.shadow_dx * height;
      const vf sy = ey - c.shadow_dy * height;
      // Far from both the object and its shadow (the ragged radius is at most 1.5 radius): the
      // coverages below would be exactly 0.
      const vf reach = 1.6f * radius + f + 0.1f;
      const vi near =
          (type != 0) & ((ex * ex + ey * ey < reach * reach) | (sx * sx + sy * sy < reach * reach));
      if (movemask(near)) {
        // No objects on roads.
        const vf clear0 = road_distance(c, 0, ox, oy) - c.road_hw[0] - radius - 1.0f;
        const vf clear1 = road_distance(c, 1, ox, oy) - c.road_hw[1] - radius - 1.0f;
        const vi present = (type != 0) & (clear0 > 0.0f) & (clear1 > 0.0f);
        const vf rr = present ? radius * (1.0f + 0.5f * (mid - 1.0f)) : splat(0.0f);  // ragged
        const vf cs = disc_coverage(vsqrt(sx * sx + sy * sy), rr * 0.95f, inv_f);
        const vf sh = 1.0f - 0.42f * cs;
        R *= sh;
        G *= sh;
        B *= sh;
        const vf d = vsqrt(ex * ex + ey * ey);
        const vf co = disc_coverage(d, rr, inv_f);
        if (movemask(co > 0.0f)) {
          const vf inv_r = 1.0f / vmax(radius, splat(0.01f));
          const vf side = clamp01(0.5f + 0.5f * (ex * c.sun[0] + ey * c.sun[1]) * inv_r);
          const vf dome = clamp01(1.0f - d * inv_r);
          const vf shade = 0.84f + 0.32f * to_f((vi)((vu)e >> 26)) * (1.0f / 63.0f);
          const vf var = (1.0f + 0.9f * (mid - 1.0f)) * (1.0f + 0.5f * (fine - 1.0f)) *
                         (0.5f + 0.45f * side + 0.3f * dome) * shade;
          R = lerp(R, lut8(c.obj_r, type) * var, co);
          G = lerp(G, lut8(c.obj_g, type) * var, co);
          B = lerp(B, lut8(c.obj_b, type) * var, co);
        }
      }
    }
  }
  // Sun light, haze.
  const vf light = splat(c.ground_gain);  // cloud shadows are baked into the tint
  const vf fog = vexp2(-t * c.haze_k);
  vf s2 = vmax(sd, splat(0.0f));
  s2 = s2 * s2;
  s2 = s2 * s2;
  s2 = s2 * s2;
  const vf hz_r = c.haze_rgb[0] + c.haze_sun[0] * s2;
  const vf hz_g = c.haze_rgb[1] + c.haze_sun[1] * s2;
  const vf hz_b = c.haze_rgb[2] + c.haze_sun[2] * s2;
  return {lerp(hz_r, R * (light * c.sun_rgb[0]), fog), lerp(hz_g, G * (light * c.sun_rgb[1]), fog),
          lerp(hz_b, B * (light * c.sun_rgb[2]), fog)};
}

/// Sky radiance along world directions (dz <= 0): octahedral sky map (gradient, clouds, hills;
/// alpha = sun transmittance) plus the sun's disc, glare and halo.
VI Rgb shade_sky(const Consts& c, vf dx, vf dy, vf dz, vf sd) {
  const vf s = vabs(dx) + vabs(dy) + vabs(dz);
  const vf px = dx / s;
  const vf py = dy / s;
  const float hn = 0.5f * static_cast<float>(c.sky_n);
  const float lim = static_cast<float>(c.sky_n) - 1.001f;
  const vf U = vmin(vmax((px + py + 1.0f) * hn - 0.5f, splat(0.0f)), splat(lim));
  const vf V = vmin(vmax((px - py + 1.0f) * hn - 0.5f, splat(0.0f)), splat(lim));
  const vi iu = trunc_i(U);
  const vi iv = trunc_i(V);
  const vf fu = U - to_f(iu);
  const vf fv = V - to_f(iv);
  const auto* t = reinterpret_cast<const std::int32_t*>(c.sky);
  const vi i00 = iv * c.sky_n + iu;
  const vi p00 = gather(t, i00);
  const vi p01 = gather(t, i00 + 1);
  const vi p10 = gather(t, i00 + c.sky_n);
  const vi p11 = gather(t, i00 + c.sky_n + 1);
  const Rgb a = unpack_rgb(p00), b = unpack_rgb(p01), d = unpack_rgb(p10), e = unpack_rgb(p11);
  const vf A = lerp(lerp(to_f((p00 >> 24) & 255), to_f((p01 >> 24) & 255), fu),
                    lerp(to_f((p10 >> 24) & 255), to_f((p11 >> 24) & 255), fu), fv) *
               (1.0f / 255.0f);
  Rgb out{lerp(lerp(a.r, b.r, fu), lerp(d.r, e.r, fu), fv),
          lerp(lerp(a.g, b.g, fu), lerp(d.g, e.g, fu), fv),
          lerp(lerp(a.b, b.b, fu), lerp(d.b, e.b, fu), fv)};
  const vf e1 = sd - 1.0f;
  const vf sun =
      (c.sun_disc * vexp2(e1 * c.sun_disc_k) + c.sun_glare * vexp2(e1 * c.sun_glare_k)) * A +
      c.sun_halo * vexp2(e1 * c.sun_halo_k) * (0.4f + 0.6f * A);
  out.r += sun * c.sun_rgb[0];
  out.g += sun * c.sun_rgb[1];
  out.b += sun * c.sun_rgb[2];
  return out;
}

/// Radiance along VL camera-frame rays with angular footprints fa.
VI Rgb shade_batch(const Consts& c, vf cx, vf cy, vf cz, vf fa) {
  const vf dx = c.R[0] * cx + c.R[1] * cy + c.R[2] * cz;
  const vf dy = c.R[3] * cx + c.R[4] * cy + c.R[5] * cz;
  const vf dz = c.R[6] * cx + c.R[7] * cy + c.R[8] * cz;
  const vf sd = dx * c.sun[0] + dy * c.sun[1] + dz * c.sun[2];
  const std::uint64_t ground = movemask(dz > 0.0f);
  Rgb g{}, s{};
  if (ground) {
    const vf inv_dz = 1.0f / vmax(dz, splat(1e-6f));
    const vf t = vmin(c.h * inv_dz, splat(1e5f));
    const vf rx = t * dx;
    const vf ry = t * dy;
    const vf q = (t * fa) * (t * fa) * inv_dz;
    const vf f = vmax(vsqrt(q), splat(1e-4f));
    const vf lf = 0.5f * vlog2_rough(vmax(q, splat(1e-8f)));
    g = shade_ground(c, c.cam_x + rx, c.cam_y + ry, rx, ry, t, f, lf, sd);
    if (ground == kAllLanes) return g;
  }
  s = shade_sky(c, dx, dy, dz, sd);
  if (!ground) return s;
  const vi m = dz > 0.0f;
  return {m ? g.r : s.r, m ? g.g : s.g, m ? g.b : s.b};
}

VI vu to_byte(vf v, float exposure) {
  v = vmin(vmax(v * exposure, splat(0.0f)), splat(255.0f)) + 0.5f;
  return (vu)trunc_i(v);
}

}  // namespace

void shade_bgrx(const KernelInput& in, const RayArrays& rays, std::uint32_t* out) {
  const Consts c = in;  // a local copy: nothing the loop writes can alias it
  const std::size_t n = rays.n;
  for (std::size_t i = 0; i < n; i += VL) {
    const Rgb v = shade_batch(c, load(rays.x + i), load(rays.y + i), load(rays.z + i),
                              load(rays.footprint + i));
    const vu px = to_byte(v.b, c.exposure) | (to_byte(v.g, c.exposure) << 8) |
                  (to_byte(v.r, c.exposure) << 16) | 0xff000000u;
    std::memcpy(out + i, &px, sizeof px);
  }
}

void shade_rgb(const KernelInput& in, const RayArrays& rays, float* r, float* g, float* b) {
  const Consts c = in;
  const std::size_t n = rays.n;
  for (std::size_t i = 0; i < n; i += VL) {
    const Rgb v = shade_batch(c, load(rays.x + i), load(rays.y + i), load(rays.z + i),
                              load(rays.footprint + i));
    store(r + i, v.r);
    store(g + i, v.g);
    store(b + i, v.b);
  }
}

void add_noise(std::uint8_t* data, std::size_t n, std::uint64_t seed, double sigma) {
  if (!(sigma > 0)) return;
  // 32 xorshift32 streams seeded from the seed; byte i takes the next output of stream i % 32.
  // Irwin-Hall: the sum of the output's four bytes has mean 510 and sd 147.8; it is scaled to
  // sigma in Q15 and rounded, all in integers, so every ISA gives the same bytes.
  const double q = std::min(sigma / 147.80 * 32768.0 + 0.5, 32767.0);
  const std::int32_t k = static_cast<std::int32_t>(q);
  const std::uint32_t key_a = static_cast<std::uint32_t>(seed) ^ 0x6A09E667u;
  const std::uint32_t key_b = static_cast<std::uint32_t>(seed >> 32) * 0xBB67AE85u + 0x3C6EF372u;
  alignas(64) std::uint32_t st[32];
  for (std::uint32_t j = 0; j < 32; ++j) st[j] = hash2s(j, key_b, key_a) | 1u;
  std::size_t i = 0;
#if VIREO_KERNEL_ISA == 2
  {
    // Two steps of the 32 streams (two registers of 16) per 64 bytes.
    __m512i s0 = _mm512_load_si512(st);
    __m512i s1 = _mm512_load_si512(st + 16);
    const __m512i m16 = _mm512_set1_epi32(0x00FF00FF);
    const __m512i lo16 = _mm512_set1_epi32(0xFFFF);
    const __m512i mean = _mm512_set1_epi32(510);
    const __m512i kk = _mm512_set1_epi16(static_cast<short>(k));
    const __m512i order = _mm512_setr_epi64(0, 2, 4, 6, 1, 3, 5, 7);
    auto step = [](__m512i x) {
      x = _mm512_xor_si512(x, _mm512_slli_epi32(x, 13));
      x = _mm512_xor_si512(x, _mm512_srli_epi32(x, 17));
      return _mm512_xor_si512(x, _mm512_slli_epi32(x, 5));
    };
    auto centred_sum = [&](__m512i h) {
      const __m512i pair = _mm512_add_epi32(_mm512_and_si512(h, m16),
                                            _mm512_and_si512(_mm512_srli_epi32(h, 8), m16));
      return _mm512_sub_epi32(
          _mm512_add_epi32(_mm512_and_si512(pair, lo16), _mm512_srli_epi32(pair, 16)), mean);
    };
    for (; i + 64 <= n; i += 64) {
      s0 = step(s0);
      s1 = step(s1);
      const __m512i a = _mm512_mulhrs_epi16(
          _mm512_permutexvar_epi64(order, _mm512_packs_epi32(centred_sum(s0), centred_sum(s1))),
          kk);
      s0 = step(s0);
      s1 = step(s1);
      const __m512i b = _mm512_mulhrs_epi16(
          _mm512_permutexvar_epi64(order, _mm512_packs_epi32(centred_sum(s0), centred_sum(s1))),
          kk);
      const __m512i px = _mm512_loadu_si512(data + i);
      const __m512i pa = _mm512_adds_epi16(_mm512_cvtepu8_epi16(_mm512_castsi512_si256(px)), a);
      const __m512i pb =
          _mm512_adds_epi16(_mm512_cvtepu8_epi16(_mm512_extracti64x4_epi64(px, 1)), b);
      _mm512_storeu_si512(data + i, _mm512_permutexvar_epi64(order, _mm512_packus_epi16(pa, pb)));
    }
    _mm512_store_si512(st, s0);
    _mm512_store_si512(st + 16, s1);
  }
#endif
#if VIREO_KERNEL_ISA >= 1
  {
    __m256i s0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st));
    __m256i s1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st + 8));
    __m256i s2 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st + 16));
    __m256i s3 = _mm256_load_si256(reinterpret_cast<const __m256i*>(st + 24));
    const __m256i m16 = _mm256_set1_epi32(0x00FF00FF);
    const __m256i lo16 = _mm256_set1_epi32(0xFFFF);
    const __m256i mean = _mm256_set1_epi32(510);
    const __m256i kk = _mm256_set1_epi16(static_cast<short>(k));
    auto step = [](__m256i x) {
      x = _mm256_xor_si256(x, _mm256_slli_epi32(x, 13));
      x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 17));
      return _mm256_xor_si256(x, _mm256_slli_epi32(x, 5));
    };
    auto centred_sum = [&](__m256i h) {
      const __m256i pair = _mm256_add_epi32(_mm256_and_si256(h, m16),
                                            _mm256_and_si256(_mm256_srli_epi32(h, 8), m16));
      return _mm256_sub_epi32(
          _mm256_add_epi32(_mm256_and_si256(pair, lo16), _mm256_srli_epi32(pair, 16)), mean);
    };
    for (; i + 32 <= n; i += 32) {
      s0 = step(s0);
      s1 = step(s1);
      s2 = step(s2);
      s3 = step(s3);
      const __m256i a = _mm256_mulhrs_epi16(
          _mm256_permute4x64_epi64(_mm256_packs_epi32(centred_sum(s0), centred_sum(s1)), 0xD8), kk);
      const __m256i b = _mm256_mulhrs_epi16(
          _mm256_permute4x64_epi64(_mm256_packs_epi32(centred_sum(s2), centred_sum(s3)), 0xD8), kk);
      const __m256i px = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(data + i));
      const __m256i pa = _mm256_adds_epi16(_mm256_cvtepu8_epi16(_mm256_castsi256_si128(px)), a);
      const __m256i pb =
          _mm256_adds_epi16(_mm256_cvtepu8_epi16(_mm256_extracti128_si256(px, 1)), b);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(data + i),
                          _mm256_permute4x64_epi64(_mm256_packus_epi16(pa, pb), 0xD8));
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(st), s0);
    _mm256_store_si256(reinterpret_cast<__m256i*>(st + 8), s1);
    _mm256_store_si256(reinterpret_cast<__m256i*>(st + 16), s2);
    _mm256_store_si256(reinterpret_cast<__m256i*>(st + 24), s3);
  }
#endif
  for (; i < n; i += 32) {
    for (std::size_t j = 0; j < 32 && i + j < n; ++j) {
      std::uint32_t x = st[j];
      x ^= x << 13;
      x ^= x >> 17;
      x ^= x << 5;
      st[j] = x;
      const std::int32_t sum =
          static_cast<std::int32_t>((x & 255) + ((x >> 8) & 255) + ((x >> 16) & 255) + (x >> 24)) -
          510;
      const std::int32_t v = data[i + j] + ((sum * k + 16384) >> 15);
      data[i + j] = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
    }
  }
}

void blur3(const std::uint8_t* src, std::uint8_t* dst, int width, int height, int k0, int k1,
           std::uint8_t* scratch) {
  // Separable [k1 k0 k1] / 256 on a 3-channel 8-bit image, reflect-101 borders, rounding after
  // each pass; integers only, so every ISA gives the same bytes. `scratch` holds 3 width + 6.
  const int row_bytes = 3 * width;
  std::uint8_t* vb = scratch + 3;
  for (int y = 0; y < height; ++y) {
    const int ya = y == 0 ? (height > 1 ? 1 : 0) : y - 1;
    const int yc = y == height - 1 ? (height > 1 ? height - 2 : 0) : y + 1;
    const std::uint8_t* a = src + static_cast<std::size_t>(ya) * row_bytes;
    const std::uint8_t* b = src + static_cast<std::size_t>(y) * row_bytes;
    const std::uint8_t* c = src + static_cast<std::size_t>(yc) * row_bytes;
    int i = 0;
#if VIREO_KERNEL_ISA >= 1
    const __m256i kk0 = _mm256_set1_epi16(static_cast<short>(k0));
    const __m256i kk1 = _mm256_set1_epi16(static_cast<short>(k1));
    const __m256i half = _mm256_set1_epi16(128);
    auto pass = [&](const std::uint8_t* p, const std::uint8_t* q, const std::uint8_t* r) {
      const __m256i x = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
      const __m256i m = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q)));
      const __m256i z = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(r)));
      const __m256i s =
          _mm256_add_epi16(_mm256_add_epi16(_mm256_mullo_epi16(_mm256_add_epi16(x, z), kk1),
                                            _mm256_mullo_epi16(m, kk0)),
                           half);
      const __m256i v = _mm256_srli_epi16(s, 8);
      return _mm256_castsi256_si128(_mm256_permute4x64_epi64(_mm256_packus_epi16(v, v), 0x08));
    };
#if VIREO_KERNEL_ISA == 2
    const __m512i zk0 = _mm512_set1_epi16(static_cast<short>(k0));
    const __m512i zk1 = _mm512_set1_epi16(static_cast<short>(k1));
    const __m512i zhalf = _mm512_set1_epi16(128);
    auto pass32 = [&](const std::uint8_t* p, const std::uint8_t* q, const std::uint8_t* r) {
      const __m512i x =
          _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
      const __m512i m =
          _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(q)));
      const __m512i z =
          _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(r)));
      const __m512i sum =
          _mm512_add_epi16(_mm512_add_epi16(_mm512_mullo_epi16(_mm512_add_epi16(x, z), zk1),
                                            _mm512_mullo_epi16(m, zk0)),
                           zhalf);
      return _mm512_cvtepi16_epi8(_mm512_srli_epi16(sum, 8));
    };
#endif
#if VIREO_KERNEL_ISA == 2
    for (; i + 32 <= row_bytes; i += 32) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(vb + i), pass32(a + i, b + i, c + i));
    }
#endif
    for (; i + 16 <= row_bytes; i += 16) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(vb + i), pass(a + i, b + i, c + i));
    }
#endif
    for (; i < row_bytes; ++i)
      vb[i] = static_cast<std::uint8_t>((k1 * (a[i] + c[i]) + k0 * b[i] + 128) >> 8);
    for (int k = 0; k < 3; ++k) {
      vb[k - 3] = width > 1 ? vb[3 + k] : vb[k];
      vb[row_bytes + k] = width > 1 ? vb[row_bytes - 6 + k] : vb[k];
    }
    std::uint8_t* out = dst + static_cast<std::size_t>(y) * row_bytes;
    i = 0;
#if VIREO_KERNEL_ISA == 2
    for (; i + 32 <= row_bytes; i += 32) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i),
                          pass32(vb + i - 3, vb + i, vb + i + 3));
    }
#endif
#if VIREO_KERNEL_ISA >= 1
    for (; i + 16 <= row_bytes; i += 16) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), pass(vb + i - 3, vb + i, vb + i + 3));
    }
#endif
    for (; i < row_bytes; ++i) {
      out[i] = static_cast<std::uint8_t>((k1 * (vb[i - 3] + vb[i + 3]) + k0 * vb[i] + 128) >> 8);
    }
  }
}
