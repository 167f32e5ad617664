// Builds the sky of a World: the sun, the skyline hills and the octahedral sky map (gradient,
// clouds seen on a layer 1.5 km up, hills), all in linear 8-bit-scale radiance.
#include "render/world_data.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace vireo::render::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Vec3 {
  double x, y, z;
};

double mix(double a, double b, double t) {
  return a + (b - a) * t;
}
double smooth01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

/// Periodic 1-D fractal noise over [0, 1), values roughly in [-1, 1].
std::vector<double> fbm1(int n, int lo, int hi, double beta, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> out(n, 0.0);
  double norm = 0;
  for (int cells = lo; cells <= hi; cells *= 2) {
    std::vector<double> lat(cells);
    for (double& v : lat) v = u(rng);
    const double amp = std::pow(1.0 / cells, beta);
    norm += amp;
    for (int i = 0; i < n; ++i) {
      const double p = static_cast<double>(i) / n * cells;
      const int a = static_cast<int>(std::floor(p));
      const double f = p - a;
      const double w = f * f * (3 - 2 * f);
      out[i] += amp * mix(lat[a % cells], lat[(a + 1) % cells], w);
    }
  }
  for (double& v : out) v /= norm;
  return out;
}

/// A float pyramid of the cloud density (0..1), periodic, for filtered lookups when building.
struct CloudPyramid {
  std::vector<std::vector<float>> lev;
  int n0 = 0;
  float texel_m = 8;

  explicit CloudPyramid(const LumMip& c) : n0(c.size()), texel_m(c.texel_m) {
    std::vector<float> l0(static_cast<std::size_t>(n0) * n0);
    for (int y = 0; y < n0; ++y) {
      for (int x = 0; x < n0; ++x) {
        l0[static_cast<std::size_t>(y) * n0 + x] =
            c.data[static_cast<std::size_t>(y) * (n0 + 4) + x] / 255.0f;
      }
    }
    lev.push_back(std::move(l0));
    for (int n = n0 / 2; n >= 1; n /= 2) {
      const std::vector<float>& up = lev.back();
      std::vector<float> dn(static_cast<std::size_t>(n) * n);
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          const std::size_t i = static_cast<std::size_t>(2 * y) * (2 * n) + 2 * x;
          dn[static_cast<std::size_t>(y) * n + x] =
              0.25f * (up[i] + up[i + 1] + up[i + 2 * n] + up[i + 2 * n + 1]);
        }
      }
      lev.push_back(std::move(dn));
    }
  }

  /// Density at ground-plane metres (x, y) filtered over a footprint of `fp_m` metres.
  double sample(double x, double y, double fp_m) const {
    const double lf = std::log2(std::max(fp_m / texel_m, 1.0));
    const int l0 = std::min(static_cast<int>(lf), static_cast<int>(lev.size()) - 1);
    const int l1 = std::min(l0 + 1, static_cast<int>(lev.size()) - 1);
    const double t = std::clamp(lf - l0, 0.0, 1.0);
    return mix(at(l0, x, y), at(l1, x, y), t);
  }
  double at(int l, double x, double y) const {
    const int n = n0 >> l;
    const double tx = x / (texel_m * (1 << l)) - 0.5;
    const double ty = y / (texel_m * (1 << l)) - 0.5;
    const double fx = std::floor(tx), fy = std::floor(ty);
    const double ax = tx - fx, ay = ty - fy;
    auto wrap = [n](double v) {
      const long long i = static_cast<long long>(v) % n;
      return static_cast<int>(i < 0 ? i + n : i);
    };
    const int x0 = wrap(fx), x1 = wrap(fx + 1), y0 = wrap(fy), y1 = wrap(fy + 1);
    const std::vector<float>& d = lev[l];
    const auto v = [&](int xx, int yy) { return d[static_cast<std::size_t>(yy) * n + xx]; };
    return mix(mix(v(x0, y0), v(x1, y0), ax), mix(v(x0, y1), v(x1, y1), ax), ay);
  }
};

}  // namespace

void build_sky(WorldData& w) {
  const WorldConfig& cfg = w.config;
  std::mt19937 rng(static_cast<std::uint32_t>(cfg.seed * 0x9E3779B97F4A7C15ull >> 32) ^
                   0x5bd1e995u);

  // Sun and light.
  const double el = cfg.sun_elevation_rad;
  const double az = cfg.sun_azimuth_rad;
  const Vec3 sun{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el)};
  w.sun[0] = static_cast<float>(sun.x);
  w.sun[1] = static_cast<float>(sun.y);
  w.sun[2] = static_cast<float>(sun.z);
  const double low = std::clamp(1.0 - el / 0.45, 0.0, 1.0);  // 1 at the horizon, 0 above ~26 deg
  w.sun_rgb[0] = 1.0f;
  w.sun_rgb[1] = static_cast<float>(mix(0.98, 0.82, low));
  w.sun_rgb[2] = static_cast<float>(mix(0.94, 0.62, low));
  w.ground_gain = static_cast<float>(
      std::clamp(0.5 + 0.5 * std::sin(std::max(el, 0.0)) / std::sin(0.8), 0.4, 1.12));
  w.haze_rgb[0] = static_cast<float>(mix(158, 168, low));
  w.haze_rgb[1] = static_cast<float>(mix(166, 160, low));
  w.haze_rgb[2] = static_cast<float>(mix(176, 158, low));
  w.haze_sun_rgb[0] = static_cast<float>(mix(55, 90, low));
  w.haze_sun_rgb[1] = static_cast<float>(mix(48, 60, low));
  w.haze_sun_rgb[2] = static_cast<float>(mix(32, 25, low));

  // Skyline: rolling hills plus tree lines, in [0, hills_max].
  const int nh = 4096;
  {
    const std::vector<double> hills = fbm1(nh, 4, 64, 0.7, rng);
    const std::vector<double> trees = fbm1(nh, 128, 1024, 0.2, rng);
    const std::vector<double> woods = fbm1(nh, 8, 32, 0.5, rng);
    w.hills.resize(nh);
    for (int i = 0; i < nh; ++i) {
      const double wood = smooth01((woods[i] + 0.1) * 3);
      const double h = 0.3 + 0.75 * hills[i] + 0.3 * wood * (0.55 + 0.45 * trees[i]);
      w.hills[i] = static_cast<float>(cfg.hills_max_elevation_rad * std::clamp(h, 0.0, 1.0));
    }
  }
  auto hill_at = [&](double azimuth) {
    double p = azimuth / (2 * kPi);
    p -= std::floor(p);
    const double x = p * nh;
    const int i = static_cast<int>(x) % nh;
    const double f = x - std::floor(x);
    return mix(w.hills[i], w.hills[(i + 1) % nh], f);
  };

  // Sky map: octahedral projection of the upper hemisphere, square rotated by 45 degrees.
  const CloudPyramid clouds(w.clouds);
  const int n = 1024;
  w.sky_n = n;
  w.sky.assign(static_cast<std::size_t>(n) * n, 0);
  const double texel_rad = 2.4 / n;
  const double zen[3] = {mix(58, 70, low), mix(108, 104, low), mix(196, 170, low)};
  const double hor[3] = {mix(178, 196, low), mix(199, 190, low), mix(226, 196, low)};
  const double warm[3] = {70, 24, -30};
  const double lit[3] = {246, 247, 250};
  const double base[3] = {mix(176, 160, low), mix(180, 150, low), mix(192, 150, low)};
  const double hill_far[3] = {104, 118, 122};
  const double hill_near[3] = {62, 80, 60};
  for (int iv = 0; iv < n; ++iv) {
    for (int iu = 0; iu < n; ++iu) {
      const double a = (iu + 0.5) / n * 2 - 1;
      const double b = (iv + 0.5) / n * 2 - 1;
      const double px = 0.5 * (a + b);
      const double py = 0.5 * (a - b);
      const double pz = -(1 - std::abs(px) - std::abs(py));
      const double norm = std::sqrt(px * px + py * py + pz * pz);
      const Vec3 d{px / norm, py / norm, pz / norm};
      const double e = std::asin(std::clamp(-d.z, 0.0, 1.0));
      const double azi = std::atan2(d.y, d.x);
      const double cos_sun = d.x * sun.x + d.y * sun.y + d.z * sun.z;
      // Gradient, warmer towards a low sun.
      const double tz = 1 - std::exp(-e / 0.3);
      const double near_sun = std::pow(std::max(cos_sun, 0.0), 3) * std::exp(-e / 0.2) * low;
      double col[3];
      for (int k = 0; k < 3; ++k) col[k] = mix(hor[k], zen[k], tz) + warm[k] * near_sun;
      // Clouds on a layer cloud_height_m up, filtered over the texel's footprint, fading into
      // the horizon with distance.
      double trans = 1;
      const double sin_e = std::max(std::sin(e), 1e-3);
      const double dist = std::min(w.cloud_height_m / sin_e, 120000.0);
      const double cx = d.x / sin_e * w.cloud_height_m;
      const double cy = d.y / sin_e * w.cloud_height_m;
      const double fp = dist * texel_rad / sin_e;
      const double dens = cfg.cloud_cover > 0 ? clouds.sample(cx, cy, fp) : 0.0;
      if (dens > 0) {
        const double fade = std::exp(-dist / 35000.0);
        const double thick = std::pow(dens, 1.6);
        const double silver = std::pow(std::max(cos_sun, 0.0), 6) * (1 - dens) * 35;
        for (int k = 0; k < 3; ++k) {
          const double c = mix(lit[k], base[k], std::clamp(thick, 0.0, 1.0)) + silver;
          const double cc = mix(col[k], c, fade);
          col[k] = mix(col[k], cc, std::clamp(dens * 1.3, 0.0, 1.0));
        }
        trans = 1 - 0.985 * std::clamp(dens * 1.8, 0.0, 1.0);
      }
      // Hills and tree lines on the skyline (at infinity), hazed.
      if (cfg.hills_max_elevation_rad > 0) {
        const double hz = hill_at(azi);
        const double cov = std::clamp((hz - e) / texel_rad + 0.5, 0.0, 1.0);
        if (cov > 0) {
          const double rel = hz > 0 ? std::clamp(e / hz, 0.0, 1.0) : 0.0;
          for (int k = 0; k < 3; ++k) {
            const double hc = mix(hill_near[k], hill_far[k], 0.3 + 0.5 * rel);
            col[k] = mix(col[k], hc, cov);
          }
          trans *= 1 - cov;
        }
      }
      auto byte = [](double v) {
        return static_cast<std::uint32_t>(std::clamp(v + 0.5, 0.0, 255.0));
      };
      w.sky[static_cast<std::size_t>(iv) * n + iu] =
          byte(col[0]) | (byte(col[1]) << 8) | (byte(col[2]) << 16) | (byte(255 * trans) << 24);
    }
  }
}

}  // namespace vireo::render::detail
